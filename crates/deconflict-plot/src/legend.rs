//! The legend column drawn to the right of each chart, so that it never covers data.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::scene::AreaResult;
use crate::style::{diamond, triangle, FONT, LEGEND_SIZE};

/// What is drawn in front of a legend entry's text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Key {
    /// A solid line.
    Line(RGBColor),
    /// A dashed line.
    Dashed(RGBColor),
    /// A dotted line.
    Dotted(RGBColor),
    /// The start marker.
    Triangle(RGBColor),
    /// A goal (`true`: with a centre dot) or waypoint diamond outline.
    Diamond(RGBColor, bool),
    /// A vehicle-size circle.
    Ring(RGBColor),
    /// A filled box (shaded regions).
    Swatch(RGBColor),
    /// Nothing: the entry continues the text of the one above.
    Blank,
}

/// One line of the legend.
#[derive(Debug, Clone)]
pub(crate) struct Entry {
    pub(crate) key: Key,
    pub(crate) text: String,
}

impl Entry {
    pub(crate) fn new(key: Key, text: impl Into<String>) -> Self {
        Self {
            key,
            text: text.into(),
        }
    }
}

const ROW: i32 = 25;
const GROUP_GAP: i32 = 14;
const KEY_X0: i32 = 8;
const KEY_X1: i32 = 46;
const TEXT_X: i32 = 54;
/// Longest label shown; longer ones are cut with an ellipsis.
const MAX_CHARS: usize = 19;

/// Draws `groups` of entries top-down from `top` pixels, a gap between groups. The first group
/// is cut short (ending in "… and N more") when all would not fit.
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    top: i32,
    groups: &[Vec<Entry>],
) -> AreaResult<DB> {
    let height = area.dim_in_pixel().1 as i32;
    let rest: i32 = groups
        .iter()
        .skip(1)
        .map(|g| GROUP_GAP + ROW * g.len() as i32)
        .sum();
    let room_first = ((height - top - rest - ROW / 2) / ROW).max(1) as usize;
    let mut y = top + ROW / 2;
    for (gi, group) in groups.iter().enumerate() {
        if gi > 0 {
            y += GROUP_GAP;
        }
        let (shown, hidden) = if gi == 0 && group.len() > room_first {
            (room_first - 1, group.len() - (room_first - 1))
        } else {
            (group.len(), 0)
        };
        for e in &group[..shown] {
            key(area, e.key, y)?;
            label(area, &e.text, TEXT_X, y)?;
            y += ROW;
        }
        if hidden > 0 {
            label(area, &format!("… and {hidden} more"), TEXT_X, y)?;
            y += ROW;
        }
    }
    Ok(())
}

/// `text` broken after commas into lines that fit a legend row, at most `max_lines` (the
/// last one is cut with an ellipsis by the legend if the rest does not fit).
pub(crate) fn wrap(text: &str, max_lines: usize) -> Vec<String> {
    let mut lines: Vec<String> = vec![String::new()];
    for word in text.split_inclusive(", ") {
        let full = lines.len() == max_lines;
        let cur = lines.last_mut().expect("one line at least");
        let fits = cur.chars().count() + word.trim_end().chars().count() <= MAX_CHARS;
        if cur.is_empty() || fits || full {
            cur.push_str(word);
        } else {
            lines.push(word.to_owned());
        }
    }
    lines.iter().map(|l| l.trim_end().to_owned()).collect()
}

fn label<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    x: i32,
    y: i32,
) -> AreaResult<DB> {
    let text: String = if text.chars().count() > MAX_CHARS {
        text.chars()
            .take(MAX_CHARS - 1)
            .chain(std::iter::once('…'))
            .collect()
    } else {
        text.to_owned()
    };
    let style = TextStyle::from((FONT, LEGEND_SIZE).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    area.draw(&Text::new(text, (x, y), style))
}

fn key<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, key: Key, y: i32) -> AreaResult<DB> {
    let line = vec![(KEY_X0, y), (KEY_X1, y)];
    let mid = (KEY_X0 + KEY_X1) / 2;
    match key {
        Key::Line(c) => area.draw(&PathElement::new(line, c.stroke_width(3))),
        Key::Dashed(c) => area.draw(&DashedPathElement::new(line, 9, 5, c.stroke_width(2))),
        Key::Dotted(c) => {
            for x in (KEY_X0..=KEY_X1).step_by(7) {
                area.draw(&Circle::new((x, y), 2, c.filled()))?;
            }
            Ok(())
        }
        Key::Triangle(c) => {
            let pts: Vec<_> = triangle(0.0, 8.0)
                .into_iter()
                .map(|(dx, dy)| (mid + dx, y + dy))
                .collect();
            area.draw(&Polygon::new(pts.clone(), c.filled()))?;
            let mut outline = pts.clone();
            outline.push(pts[0]);
            area.draw(&PathElement::new(outline, BLACK.stroke_width(1)))
        }
        Key::Diamond(c, filled) => {
            let mut outline: Vec<_> = diamond(9)
                .into_iter()
                .map(|(dx, dy)| (mid + dx, y + dy))
                .collect();
            outline.push(outline[0]);
            area.draw(&PathElement::new(outline, c.stroke_width(2)))?;
            if filled {
                area.draw(&Circle::new((mid, y), 3, c.filled()))?;
            }
            Ok(())
        }
        Key::Ring(c) => area.draw(&Circle::new((mid, y), 9, c.stroke_width(2))),
        Key::Swatch(c) => area.draw(&Rectangle::new(
            [(KEY_X0, y - 8), (KEY_X1, y + 8)],
            c.filled(),
        )),
        Key::Blank => Ok(()),
    }
}
