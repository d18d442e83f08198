//! The analysis table of the active polygon, the bottom panel's second tab:
//! the summary of the modified and the comparison curve side by side
//! ([`crate::geom::analysis::Summary`]), and the per-level table with the
//! paper's bounds (eq. 12 and 13 for MLR, eq. 23 for M4Pt) and the
//! curvature jumps with their rates, the stepped level's row highlighted,
//! and the smoothness verdict below it. "Copy CSV" puts both tables on the clipboard
//! ([`csv`]).
//!
//! The numbers come from [`crate::app::analysis`], which computes them only
//! while this tab is shown and again only when a curve's revision changes.

use egui::RichText;

use crate::app::EditorApp;
use crate::app::analysis::{LevelData, SummaryData};
use crate::geom::Scheme;
use crate::geom::analysis::{LevelRow, PaperBounds, Summary, smoothness};

/// One value of the summary: a measure, or a count, which the table and the
/// CSV write as an integer (`3`, never `3.000000`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A measure (length, area, curvature…), shown by [`table_number`].
    Real(f64),
    /// A number of things (self-intersections), shown as an integer.
    Count(usize),
}

impl Value {
    /// The value as the table shows it.
    #[must_use]
    pub fn shown(self) -> String {
        match self {
            Self::Real(v) => table_number(v),
            Self::Count(n) => n.to_string(),
        }
    }

    /// The value as the CSV writes it: a measure exactly (shortest
    /// round-trip form), a count as an integer.
    #[must_use]
    pub fn exact(self) -> String {
        match self {
            Self::Real(v) => v.to_string(),
            Self::Count(n) => n.to_string(),
        }
    }
}

/// The summary's quantities: the CSV key (as `pnp-sketch analyze` spells
/// it), the table's label, and the value of a summary (`None`: not defined,
/// the area of an open curve).
type Quantity = (&'static str, &'static str, fn(&Summary) -> Option<Value>);

const QUANTITIES: [Quantity; 7] = [
    ("length", "length", |s| Some(Value::Real(s.length))),
    ("area", "area", |s| s.area.map(Value::Real)),
    ("max_abs_curvature", "max |κ|", |s| {
        Some(Value::Real(s.max_abs_curvature))
    }),
    ("bending_energy", "bending energy Σκ²ds", |s| {
        Some(Value::Real(s.bending_energy))
    }),
    ("max_abs_normal_deviation", "max |δ| (rad)", |s| {
        Some(Value::Real(s.max_abs_normal_deviation))
    }),
    ("self_intersections", "self-intersections", |s| {
        Some(Value::Count(s.self_intersections))
    }),
    ("distance_to_polygon", "distance to polygon", |s| {
        Some(Value::Real(s.distance_to_polygon))
    }),
];

/// The bounds a scheme's level table shows: CSV key, column header, value.
type BoundColumn = (&'static str, &'static str, fn(&LevelRow) -> Option<f64>);

const BOUNDS: [BoundColumn; 3] = [
    ("eq12_max_normal_angle", "θ bound (eq. 12)", |r| {
        r.bounds.eq12_max_normal_angle
    }),
    ("eq13_edge_ratio", "e ratio bound (eq. 13)", |r| {
        r.bounds.eq13_edge_ratio
    }),
    ("eq23_edge_ratio", "e ratio bound (eq. 23)", |r| {
        r.bounds.eq23_edge_ratio
    }),
];

/// The smoothness columns every level table has: `D_j` and `r_j`
/// (the module `geom::analysis::smoothness`).
const JUMPS: [BoundColumn; 2] = [
    ("max_curvature_jump", "max κ jump D_j", |r| {
        r.max_curvature_jump
    }),
    ("curvature_jump_rate", "jump rate r_j", |r| {
        r.curvature_jump_rate
    }),
];

/// The smoothness verdict of a level table, as the table shows it.
#[must_use]
pub fn verdict_text(rows: &[LevelRow]) -> String {
    match smoothness(rows) {
        Some(s) => match s.mean_rate {
            Some(r) => format!(
                "smoothness {} (mean jump rate {r:.2} of the last two levels; an estimate, not a proof)",
                s.verdict.name()
            ),
            None => format!(
                "smoothness {} (curvature constant to rounding)",
                s.verdict.name()
            ),
        },
        None => "smoothness — (needs 2 levels with curvature jumps)".to_owned(),
    }
}

/// The bound columns the paper gives for `scheme`.
fn bounds_of(scheme: Scheme) -> Vec<BoundColumn> {
    match PaperBounds::of(scheme) {
        Some(PaperBounds::Mlr { .. }) => vec![BOUNDS[0], BOUNDS[1]],
        Some(PaperBounds::M4pt) => vec![BOUNDS[2]],
        None => Vec::new(),
    }
}

/// A number as the table shows it: six decimals, or six significant digits
/// in scientific notation when it is very large or small.
#[must_use]
pub fn table_number(v: f64) -> String {
    if v == 0.0 {
        "0".to_owned()
    } else if v.abs() >= 1e6 || v.abs() < 1e-4 {
        format!("{v:.5e}")
    } else {
        format!("{v:.6}")
    }
}

/// Both tables as CSV: the summary (`quantity,modified,comparison`, one row
/// per quantity, keys as `pnp-sketch analyze --format json` spells them, the
/// first row naming the schemes; with a level table, the modified curve's
/// `smoothness` verdict and `smoothness_mean_rate` last), an empty line, then
/// the level table (`level,max_edge,edge_ratio,max_normal_angle,angle_ratio`,
/// every bound the scheme has, then `max_curvature_jump,curvature_jump_rate`). Numbers are written exactly (shortest round-trip form);
/// a value that is not defined is an empty field.
#[must_use]
pub fn csv(
    schemes: (Scheme, Scheme),
    summary: Option<&SummaryData>,
    levels: Option<&LevelData>,
) -> String {
    let num = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
    let mut out = String::from("quantity,modified,comparison\n");
    out.push_str(&format!("scheme,{},{}\n", schemes.0, schemes.1));
    if let Some(s) = summary {
        for (key, _, get) in QUANTITIES {
            let exact = |v: Option<Value>| v.map_or_else(String::new, Value::exact);
            out.push_str(&format!(
                "{key},{},{}\n",
                exact(get(&s.modified)),
                exact(get(&s.comparison))
            ));
        }
    }
    if let Some(l) = levels {
        let verdict = smoothness(&l.rows);
        out.push_str(&format!(
            "smoothness,{},\nsmoothness_mean_rate,{},\n",
            verdict.map_or("", |v| v.verdict.name()),
            num(verdict.and_then(|v| v.mean_rate))
        ));
    }
    out.push('\n');
    let bounds = bounds_of(schemes.0);
    out.push_str("level,max_edge,edge_ratio,max_normal_angle,angle_ratio");
    for (key, _, _) in bounds.iter().chain(&JUMPS) {
        out.push(',');
        out.push_str(key);
    }
    out.push('\n');
    for row in levels.map_or(&[][..], |l| l.rows.as_slice()) {
        out.push_str(&format!(
            "{},{},{},{},{}",
            row.level,
            row.max_edge,
            num(row.edge_ratio),
            row.max_normal_angle,
            num(row.angle_ratio)
        ));
        for (_, _, get) in bounds.iter().chain(&JUMPS) {
            out.push(',');
            out.push_str(&num(get(row)));
        }
        out.push('\n');
    }
    out
}

/// The table tab: the active polygon's summary and level table side by
/// side, with Copy CSV.
pub fn show(app: &mut EditorApp, ui: &mut egui::Ui) {
    let Some(c) = app.analysis.curve_ix() else {
        ui.label("No active polygon");
        return;
    };
    let Some(schemes) = app
        .doc
        .drawing()
        .curves
        .get(c)
        .map(|k| (k.scheme, k.comparison_scheme()))
    else {
        return;
    };
    let corners = app
        .doc
        .drawing()
        .curves
        .get(c)
        .map_or(0, |k| k.corners.len());
    let summary = app.analysis.summary().copied();
    if summary.is_none() {
        // Computed after the canvas's cache update, shown next frame.
        ui.ctx().request_repaint();
    }
    if ui.button("Copy CSV").clicked() {
        let text = csv(schemes, summary.as_ref(), app.analysis.levels());
        ui.ctx().copy_text(text);
        app.ui.status = Some("Copied the analysis tables as CSV".to_owned());
    }
    if app.analysis.held() {
        ui.label(format!(
            "Held during the drag (more than {} refined pairs): updated on release",
            crate::app::analysis::LIVE_MAX_PAIRS
        ));
    }
    let step = app.view.level_step;
    egui::ScrollArea::both().show(ui, |ui| {
        ui.horizontal_top(|ui| {
            summary_grid(ui, schemes, summary.as_ref());
            ui.separator();
            levels_grid(ui, schemes.0, app.analysis.levels(), step, corners);
        });
    });
}

fn summary_grid(ui: &mut egui::Ui, schemes: (Scheme, Scheme), summary: Option<&SummaryData>) {
    egui::Grid::new("analysis_summary")
        .striped(true)
        .num_columns(3)
        .show(ui, |ui| {
            ui.strong("summary");
            ui.strong(format!("{} (modified)", schemes.0));
            ui.strong(format!("{} (comparison)", schemes.1));
            ui.end_row();
            for (_, label, get) in QUANTITIES {
                ui.label(label);
                for s in summary.iter().flat_map(|s| [&s.modified, &s.comparison]) {
                    ui.monospace(get(s).map_or_else(|| "—".to_owned(), Value::shown));
                }
                ui.end_row();
            }
        });
}

/// The note under the level table of a curve with `corners` corners
/// (`None` without): its rows are measured piece by piece
/// ([`crate::geom::analysis::level_table`]).
#[must_use]
pub fn pieces_note(corners: usize, closed: bool) -> Option<String> {
    let pieces = if closed { corners } else { corners + 1 };
    let s = |k: usize| if k == 1 { "" } else { "s" };
    (corners > 0).then(|| {
        format!(
            "measured piece by piece: {pieces} open piece{} between {corners} corner{}, nothing taken across a corner",
            s(pieces),
            s(corners)
        )
    })
}

fn levels_grid(
    ui: &mut egui::Ui,
    scheme: Scheme,
    levels: Option<&LevelData>,
    step: Option<u32>,
    corners: usize,
) {
    let bounds = bounds_of(scheme);
    egui::Grid::new("analysis_levels")
        .striped(true)
        .num_columns(5 + bounds.len() + JUMPS.len())
        .show(ui, |ui| {
            for head in [
                "j",
                "max edge e^j",
                "ratio",
                "max normal angle θ^j",
                "ratio",
            ] {
                ui.strong(head);
            }
            for (_, head, _) in bounds.iter().chain(&JUMPS) {
                ui.strong(*head);
            }
            ui.end_row();
            let Some(levels) = levels else {
                return;
            };
            let highlight = ui.visuals().selection.bg_fill;
            for row in &levels.rows {
                let on = step == Some(row.level);
                let cell = |text: String| {
                    let t = RichText::new(text).monospace();
                    if on {
                        t.background_color(highlight).strong()
                    } else {
                        t
                    }
                };
                let opt = |v: Option<f64>| v.map_or_else(|| "—".to_owned(), table_number);
                ui.label(cell(row.level.to_string()));
                ui.label(cell(table_number(row.max_edge)));
                ui.label(cell(opt(row.edge_ratio)));
                ui.label(cell(table_number(row.max_normal_angle)));
                ui.label(cell(opt(row.angle_ratio)));
                for (_, _, get) in bounds.iter().chain(&JUMPS) {
                    ui.label(cell(opt(get(row))));
                }
                ui.end_row();
            }
            ui.label(verdict_text(&levels.rows));
            ui.end_row();
            if let Some(note) = pieces_note(corners, levels.closed) {
                ui.label(note);
                ui.end_row();
            }
            if let Some(e) = &levels.error {
                ui.label(e);
                ui.end_row();
            }
        });
}
