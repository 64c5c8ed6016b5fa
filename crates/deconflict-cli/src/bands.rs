//! `deconflict bands`: one CSV row per snapshot vehicle on stdout.

use std::io::Write;

use anyhow::{Context, Result};
use deconflict::{Params, Saturation};
use deconflict_sim::{push_f64, read_snapshot, snapshot_bands, snapshot_premises, VehicleBands};

use crate::cli::BandsArgs;
use crate::one_line;

/// The header of the output.
pub const HEADER: &str = "id,in_conflict,gamma_plus,gamma_minus,u,bands";

/// The columns `--monitor` appends (the guarantee monitor, docs/guarantees.md).
pub const MONITOR_COLUMNS: &str = "theorem1,theorem2,conflicts";

/// Runs `deconflict bands`, writing to `out`.
pub fn bands(args: &BandsArgs, out: &mut impl Write) -> Result<()> {
    let rows =
        read_snapshot(&args.snapshot).map_err(|e| anyhow::anyhow!(one_line(&e.to_string())))?;
    let params = Params {
        d_sep: args.dsep,
        u_max: args.umax,
        epsilon: args.eps,
        saturation: Saturation::Symmetric,
        ..Params::default()
    }
    .validated()
    .context("invalid --dsep, --umax or --eps")?;
    let result = snapshot_bands(&rows, params, args.sensing_range).map_err(|e| {
        anyhow::anyhow!("{}: {}", args.snapshot.display(), one_line(&e.to_string()))
    })?;
    let premises = if args.monitor {
        let p = snapshot_premises(&rows, params, args.sensing_range, args.dt).map_err(|e| {
            anyhow::anyhow!("{}: {}", args.snapshot.display(), one_line(&e.to_string()))
        })?;
        Some(p)
    } else {
        None
    };
    let mut text = String::with_capacity(64 * (result.len() + 1));
    text.push_str(HEADER);
    if premises.is_some() {
        text.push(',');
        text.push_str(MONITOR_COLUMNS);
    }
    text.push('\n');
    for (k, v) in result.iter().enumerate() {
        row(&mut text, v);
        if let Some(p) = premises.as_ref().map(|p| &p[k]) {
            // The row ends in a newline: the monitor's columns go before it.
            text.pop();
            text.push_str(&format!(
                ",{},{},{}\n",
                p.theorem1(),
                p.theorem2(),
                p.conflicts
            ));
        }
    }
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// `id,in_conflict,gamma_plus,gamma_minus,u,lo:hi;lo:hi` and a newline.
fn row(text: &mut String, v: &VehicleBands) {
    text.push_str(&v.id.to_string());
    text.push_str(if v.in_conflict { ",true" } else { ",false" });
    for x in [v.gamma_plus, v.gamma_minus, v.u] {
        text.push(',');
        push_f64(text, x);
    }
    text.push(',');
    for (k, &(lo, hi)) in v.bands.iter().enumerate() {
        if k > 0 {
            text.push(';');
        }
        push_f64(text, lo);
        text.push(':');
        push_f64(text, hi);
    }
    text.push('\n');
}
