//! Snapshot files: one traffic picture as CSV, header `id,x,y,heading,speed` with an
//! optional `u_desired` column. A vehicle with a `u_desired` value flies that constant
//! desired turn rate; otherwise it follows its initial heading line (eq. (43)).

use std::path::Path;

use deconflict::VehicleState;

use crate::desired::{ConstantTurn, Desired, PathFollowing};
use crate::error::{echo, SimError, MAX_ECHO_CHARS};
use crate::world::Vehicle;

/// One row of a snapshot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnapshotRow {
    /// Vehicle id.
    pub id: u32,
    /// State.
    pub state: VehicleState,
    /// Constant desired turn rate, if given.
    pub u_desired: Option<f64>,
}

const REQUIRED: [&str; 5] = ["id", "x", "y", "heading", "speed"];
const OPTIONAL: &str = "u_desired";

/// Reads a snapshot file; errors name the file, line and column.
pub fn read_snapshot(path: &Path) -> Result<Vec<SnapshotRow>, SimError> {
    let text = crate::files::read_input(path)?;
    parse_snapshot(&text).map_err(|m| SimError::file(path, m))
}

/// Parses snapshot text; the error message names the line and column.
pub fn parse_snapshot(text: &str) -> Result<Vec<SnapshotRow>, String> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| format!("line 1: {e}"))?
        .clone();
    let mut columns = [usize::MAX; 5];
    let mut u_col = None;
    for (k, h) in headers.iter().enumerate() {
        if let Some(pos) = REQUIRED.iter().position(|r| *r == h) {
            if columns[pos] != usize::MAX {
                return Err(format!("line 1: column {} appears twice", echo(h)));
            }
            columns[pos] = k;
        } else if h == OPTIONAL {
            u_col = Some(k);
        } else {
            return Err(format!(
                "line 1: unknown column {} (expected id,x,y,heading,speed and optionally u_desired)",
                echo(h)
            ));
        }
    }
    if let Some(missing) = REQUIRED.iter().zip(columns).find(|(_, c)| *c == usize::MAX) {
        return Err(format!("line 1: missing column {:?}", missing.0));
    }
    let mut rows = Vec::new();
    let mut ids = std::collections::HashMap::new();
    for record in reader.records() {
        let record = record.map_err(|e| match e.position() {
            Some(p) => format!("line {}: {e}", p.line()),
            None => e.to_string(),
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let number = |col: usize, name: &str| -> Result<f64, String> {
            let raw = record.get(col).unwrap_or("");
            let v: f64 = raw
                .parse()
                .map_err(|_| format!("line {line}: field {name}: {} is not a number", echo(raw)))?;
            if !v.is_finite() {
                return Err(format!(
                    "line {line}: field {name}: {} is not finite",
                    unquoted(raw)
                ));
            }
            Ok(v)
        };
        let raw_id = record.get(columns[0]).unwrap_or("");
        let id = parse_id(raw_id).map_err(|m| format!("line {line}: field id: {m}"))?;
        if let Some(first) = ids.insert(id, line) {
            return Err(format!(
                "line {line}: field id: duplicate id {id} (first on line {first})"
            ));
        }
        let speed = number(columns[4], "speed")?;
        if speed < 0.0 {
            return Err(format!("line {line}: field speed: {speed} must be >= 0"));
        }
        let state = VehicleState::at(number(columns[1], "x")?, number(columns[2], "y")?)
            .with_heading(number(columns[3], "heading")?)
            .with_speed(speed);
        state.validate().map_err(|e| format!("line {line}: {e}"))?;
        let u_desired = match u_col {
            Some(c) if !record.get(c).unwrap_or("").is_empty() => Some(number(c, "u_desired")?),
            _ => None,
        };
        rows.push(SnapshotRow {
            id,
            state,
            u_desired,
        });
    }
    if rows.is_empty() {
        return Err("no vehicles (the file has a header but no rows)".into());
    }
    Ok(rows)
}

/// A vehicle id: an integer from 0 to `u32::MAX`; the error says which limit was passed.
fn parse_id(raw: &str) -> Result<u32, String> {
    if let Ok(id) = raw.parse::<u32>() {
        return Ok(id);
    }
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let unsigned = raw.strip_prefix('+').unwrap_or(raw);
    if digits(unsigned) {
        Err(format!(
            "{} exceeds the largest id {}",
            unquoted(raw),
            u32::MAX
        ))
    } else if raw.strip_prefix('-').is_some_and(digits) {
        Err(format!("{} must be >= 0", unquoted(raw)))
    } else {
        Err(format!(
            "{} is not an integer (ids are 0 to {})",
            echo(raw),
            u32::MAX
        ))
    }
}

/// A value that needs no quotes (a number), as an error repeats it: whole if short, else
/// cut by [`echo`].
fn unquoted(raw: &str) -> String {
    if raw.chars().count() <= MAX_ECHO_CHARS {
        raw.to_string()
    } else {
        echo(raw)
    }
}

/// Vehicles for a snapshot: constant u_d where given, else the paper's path following.
pub fn snapshot_vehicles(rows: &[SnapshotRow], d_sep: f64) -> Vec<Vehicle> {
    rows.iter()
        .map(|r| {
            let desired = match r.u_desired {
                Some(rate) => Desired::from(ConstantTurn { rate }),
                None => Desired::from(PathFollowing::paper(&r.state)),
            };
            Vehicle {
                id: r.id,
                start: r.state,
                desired,
                cooperative: true,
                radius: d_sep / 2.0,
            }
        })
        .collect()
}
