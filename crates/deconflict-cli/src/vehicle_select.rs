//! `run --vehicles`: which vehicles the control plot draws, by id (`0,3,5`, ranges `0-9`).

use std::fmt;
use std::str::FromStr;

/// A selection of vehicle ids: single ids and inclusive ranges, e.g. `0,3,5` or `0-9,12`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VehicleSelection {
    /// Inclusive `(first, last)` ranges, `first <= last`, in the order given.
    ranges: Vec<(u32, u32)>,
}

impl FromStr for VehicleSelection {
    type Err = String;

    /// Parses `ID` and `FIRST-LAST` items separated by commas (spaces around them allowed).
    fn from_str(s: &str) -> Result<Self, String> {
        let id = |t: &str| {
            t.trim().parse::<u32>().map_err(|_| {
                format!(
                    "{:?} is not a vehicle id (ids are whole numbers from 0)",
                    t.trim()
                )
            })
        };
        let mut ranges = Vec::new();
        for item in s.split(',') {
            if item.trim().is_empty() {
                return Err(format!(
                    "{s:?} has an empty item (give ids or ranges separated by commas, e.g. 0,3,5 or 0-9)"
                ));
            }
            let range = match item.split_once('-') {
                Some((a, b)) => (id(a)?, id(b)?),
                None => {
                    let v = id(item)?;
                    (v, v)
                }
            };
            if range.0 > range.1 {
                return Err(format!(
                    "the range {}-{} is empty (write the smaller id first)",
                    range.0, range.1
                ));
            }
            ranges.push(range);
        }
        Ok(VehicleSelection { ranges })
    }
}

/// A `--vehicles` selection names an id no vehicle of the run has.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownVehicle {
    /// The first id asked for that no vehicle has.
    pub id: u32,
    /// How many vehicles the run has.
    pub vehicles: usize,
    /// Their smallest and largest id (`None` without vehicles).
    pub id_range: Option<(u32, u32)>,
}

impl fmt::Display for UnknownVehicle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid --vehicles: no vehicle has id {}", self.id)?;
        match self.id_range {
            Some((a, b)) => write!(
                f,
                " (the run's {} vehicles have ids {a} to {b})",
                self.vehicles
            ),
            None => write!(f, " (the run has no vehicles)"),
        }
    }
}

impl std::error::Error for UnknownVehicle {}

impl VehicleSelection {
    /// The positions in `ids` (the run's vehicle ids, in drawing order) of the selected
    /// vehicles, ascending; every selected id must be one of `ids`.
    ///
    /// # Runtime
    /// O(n log n + r log n) for n ids and r ranges.
    pub fn indices(&self, ids: &[u32]) -> Result<Vec<usize>, UnknownVehicle> {
        let mut sorted: Vec<(u32, usize)> = ids.iter().copied().zip(0..).collect();
        sorted.sort_unstable();
        let unknown = |id| UnknownVehicle {
            id,
            vehicles: ids.len(),
            id_range: sorted.first().zip(sorted.last()).map(|(a, b)| (a.0, b.0)),
        };
        let mut chosen = vec![false; ids.len()];
        for &(first, last) in &self.ranges {
            // Walk the sorted ids from `first`: each id up to `last` must come next.
            let mut k = sorted.partition_point(|&(id, _)| id < first);
            let mut want = first;
            loop {
                match sorted.get(k) {
                    Some(&(id, at)) if id == want => {
                        chosen[at] = true;
                        // Equal ids (not made by a scenario) are all chosen.
                        while sorted.get(k + 1).is_some_and(|&(next, _)| next == id) {
                            k += 1;
                            chosen[sorted[k].1] = true;
                        }
                    }
                    _ => return Err(unknown(want)),
                }
                if want == last {
                    break;
                }
                want += 1;
                k += 1;
            }
        }
        Ok((0..ids.len()).filter(|&i| chosen[i]).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sel(s: &str) -> VehicleSelection {
        s.parse().unwrap()
    }

    #[test]
    fn ids_and_ranges_select_positions_in_drawing_order() {
        let ids: Vec<u32> = (0..20).collect();
        assert_eq!(sel("0,3,5").indices(&ids).unwrap(), vec![0, 3, 5]);
        assert_eq!(sel("5, 0-2").indices(&ids).unwrap(), vec![0, 1, 2, 5]);
        assert_eq!(sel("18-19,19").indices(&ids).unwrap(), vec![18, 19]);
        // Positions, not ids: a world listing ids out of order.
        assert_eq!(sel("7,9").indices(&[9, 8, 7]).unwrap(), vec![0, 2]);
    }

    #[test]
    fn an_unknown_id_is_named() {
        let ids: Vec<u32> = (0..20).collect();
        let e = sel("3,25").indices(&ids).unwrap_err();
        assert_eq!(e.id, 25);
        assert_eq!(
            e.to_string(),
            "invalid --vehicles: no vehicle has id 25 (the run's 20 vehicles have ids 0 to 19)"
        );
        // A range names its first missing id, also in a gap.
        assert_eq!(sel("15-30").indices(&ids).unwrap_err().id, 20);
        assert_eq!(sel("0-3").indices(&[0, 1, 3]).unwrap_err().id, 2);
        assert_eq!(sel("0").indices(&[]).unwrap_err().id_range, None);
        // The largest id ends a range without overflow.
        assert_eq!(sel("4294967295").indices(&[u32::MAX]).unwrap(), vec![0]);
    }

    #[test]
    fn malformed_selections_are_rejected_with_the_reason() {
        for (s, why) in [
            ("", "empty item"),
            ("1,,2", "empty item"),
            ("a", "\"a\" is not a vehicle id"),
            ("-1", "\"\" is not a vehicle id"),
            ("3-1", "the range 3-1 is empty"),
            ("1-2-3", "\"2-3\" is not a vehicle id"),
        ] {
            let e = s.parse::<VehicleSelection>().unwrap_err();
            assert!(e.contains(why), "{s:?}: {e}");
        }
    }
}
