//! Frame cost of the real editor, headless: `egui::Context::run_ui` around
//! [`EditorApp::show`], then `Context::tessellate` on the frame's shapes (no
//! GPU). Also the edit latency through the curve cache, rayon across
//! polygons, and the peak memory of the stress drawing.
//!
//! `cargo bench --bench frame`; numbers and commands in
//! `docs/benchmarks-frame.md`.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

#[path = "../tests/common/faults.rs"]
mod faults;
#[path = "../tests/common/headless.rs"]
mod headless;

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, Criterion, criterion_group};
use egui::{Event, Modifiers, PointerButton, Pos2, Vec2};
use faults::minor_faults;
use headless::{Headless, big_polygon, wobble};
use pnp_sketch::app::cache::{Change, resolve_levels};
use pnp_sketch::app::example::stress_drawing;
use pnp_sketch::app::view::BottomTab;
use pnp_sketch::app::{AppOptions, CurveCache, Edit, EditorApp};
use pnp_sketch::drawing::{Curve, Drawing};
use pnp_sketch::geom::{DVec2, Pnp, Scheme};

fn bench_frames(c: &mut Criterion) {
    let mut g = c.benchmark_group("frame");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .sample_size(30);
    let cases = [
        ("example", pnp_sketch::app::example::example_drawing()),
        ("stress_50x200", stress_drawing(50, 200)),
        (
            "big_100000",
            Drawing {
                curves: vec![big_polygon(Scheme::mlr(3))],
                ..Drawing::default()
            },
        ),
    ];
    for (name, drawing) in cases {
        let mut h = Headless::new(drawing.clone());
        g.bench_function(format!("{name}_idle"), |b| {
            b.iter(|| black_box(h.frame(Vec::new())));
        });
        // Idle without tessellation: the editor's own share.
        let mut h = Headless::new(drawing.clone());
        g.bench_function(format!("{name}_idle_ui_only"), |b| {
            b.iter(|| black_box(h.run_ui(Vec::new())));
        });
        // A drag: one point moved per frame, back and forth.
        let mut h = Headless::new(drawing);
        let at = h.start_drag(0, 3);
        let mut k = 0u32;
        g.bench_function(format!("{name}_drag"), |b| {
            b.iter(|| {
                k += 1;
                let d = Vec2::new((k as f32 * 0.2).sin() * 6.0, (k as f32 * 0.13).cos() * 4.0);
                black_box(h.frame(vec![Event::PointerMoved(at + d)]))
            });
        });
        let counts = h.app.cache(0).map(|c| c.counts);
        eprintln!("{name}: curve 0 cache updates during the drag bench: {counts:?}");
    }
    g.finish();
}

/// A jittered circle stroke of radius 150 points round `centre`: 240
/// pointer positions (one a frame, as a mouse reports them), each off the
/// circle by a deterministic pseudo-random jitter of up to ±1.5 points
/// (issue 27: such strokes took seconds to fit). The stroke is resampled
/// every 2 points before the fit, so the fit's target has about 470 samples
/// whatever the number of events.
fn noisy_circle(centre: Pos2) -> Vec<Pos2> {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut jitter = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f32 / (1u64 << 53) as f32 * 3.0 - 1.5
    };
    (0..=240)
        .map(|k| {
            let a = k as f32 / 240.0 * std::f32::consts::TAU;
            Pos2::new(
                centre.x + 150.0 * a.cos() + jitter(),
                centre.y - 150.0 * a.sin() + jitter(),
            )
        })
        .collect()
}

impl Headless {
    /// Draws `path` with the Stroke tool, one frame per pointer event, and
    /// releases: the stroke's fit starts in the background.
    fn draw_stroke(&mut self, path: &[Pos2]) {
        let button = |pos, pressed| Event::PointerButton {
            pos,
            button: PointerButton::Primary,
            pressed,
            modifiers: Modifiers::NONE,
        };
        self.frame(vec![Event::PointerMoved(path[0])]);
        self.frame(vec![button(path[0], true)]);
        for &p in &path[1..] {
            self.frame(vec![Event::PointerMoved(p)]);
        }
        self.frame(vec![button(path[path.len() - 1], false)]);
    }
}

/// The example drawing's idle frame while a stroke's fit runs in the
/// background (a jittered circle stroke at the default tolerance, 2 px),
/// against the same frame with no job (`frame_job/example_idle_no_job`):
/// the UI thread never waits for the fit. Only frames that start and end
/// with the fit running are timed: when a fit ends, the frame that adds its
/// polygon is not counted, the polygon is undone and the stroke drawn
/// again, all outside the timing.
fn bench_background_fit(c: &mut Criterion) {
    let mut g = c.benchmark_group("frame_job");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .sample_size(30);
    let mut h = Headless::new(pnp_sketch::app::example::example_drawing());
    g.bench_function("example_idle_no_job", |b| {
        b.iter(|| black_box(h.frame(Vec::new())));
    });
    let mut h = Headless::new(pnp_sketch::app::example::example_drawing());
    pnp_sketch::app::commands::run(
        &mut h.app,
        pnp_sketch::app::commands::Action::Tool(pnp_sketch::app::Tool::Stroke),
    );
    let path = noisy_circle(h.app.viewport().center());
    let (mut fits, mut ended, mut timed) = (0u32, 0u32, 0u64);
    let started = std::time::Instant::now();
    g.bench_function("example_idle_fitting", |b| {
        b.iter_custom(|iters| {
            let mut spent = Duration::ZERO;
            let mut counted = 0;
            while counted < iters {
                if h.app.job().is_none() {
                    h.draw_stroke(&path);
                    fits += 1;
                }
                let t = std::time::Instant::now();
                black_box(h.frame(Vec::new()));
                let frame = t.elapsed();
                if h.app.job().is_some() {
                    spent += frame;
                    counted += 1;
                } else {
                    // This frame added the fitted polygon: not a frame
                    // "while fitting". Take the polygon back.
                    ended += 1;
                    h.app.undo();
                    h.frame(Vec::new());
                }
            }
            timed += iters;
            spent
        });
    });
    eprintln!(
        "frame_job: {fits} fits started, {ended} ended, {timed} frames timed while fitting, {:.1} s in all",
        started.elapsed().as_secs_f64()
    );
    if h.app.cancel_job() {
        eprintln!("frame_job: the last fit was still running, cancelled");
    }
    g.finish();
}

/// The analysis overlays on the stress drawing: combs on all 50 polygons and
/// the bottom panel's plot of the active one, against neither (issue 10's
/// target: at most 1.3× the idle frame); and what a drag costs with them,
/// and with the analysis table shown (its summary is recomputed at every
/// moved frame).
fn bench_analysis_overlays(c: &mut Criterion) {
    let mut g = c.benchmark_group("frame_analysis");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .sample_size(30);
    let drawing = stress_drawing(50, 200);
    type Setup = (&'static str, fn(&mut EditorApp));
    let setups: [Setup; 5] = [
        ("plain", |_| {}),
        ("combs", |app| app.settings_mut().show_comb = true),
        ("plot", |app| app.open_bottom_panel(BottomTab::Plot)),
        ("combs_plot", |app| {
            app.settings_mut().show_comb = true;
            app.open_bottom_panel(BottomTab::Plot);
        }),
        ("combs_table", |app| {
            app.settings_mut().show_comb = true;
            app.open_bottom_panel(BottomTab::Table);
        }),
    ];
    for (name, setup) in setups {
        let mut h = Headless::new(drawing.clone());
        setup(&mut h.app);
        for _ in 0..3 {
            h.frame(Vec::new());
        }
        // What the overlays add to the frame's output. The combs are two
        // meshes each (teeth, outline) of 4 vertices a tooth and 2 a tip:
        // 125k vertices with them, 81k without (145k with a feathered shape
        // per tooth). They are laid out once per change (`comb::update`):
        // laid out every frame, walking the teeth was a third of the
        // combs' cost, more than copying their vertices into the output.
        eprintln!(
            "frame_analysis/{name}: {} vertices a frame",
            h.frame(Vec::new())
        );
        g.bench_function(format!("stress_50x200_{name}_idle"), |b| {
            b.iter(|| black_box(h.frame(Vec::new())));
        });
        let at = h.start_drag(0, 3);
        let mut k = 0u32;
        g.bench_function(format!("stress_50x200_{name}_drag"), |b| {
            b.iter(|| {
                k += 1;
                let d = Vec2::new((k as f32 * 0.2).sin() * 6.0, (k as f32 * 0.13).cos() * 4.0);
                black_box(h.frame(vec![Event::PointerMoved(at + d)]))
            });
        });
        let layouts: u64 = (0..50)
            .filter_map(|c| h.app.combs().get(c, false))
            .map(|c| c.layouts())
            .sum();
        eprintln!(
            "frame_analysis/{name}: summaries computed {}, modified combs laid out {layouts} times",
            h.app.analysis().summary_count()
        );
    }
    // What the table costs a drag of one point of a 100,000-vertex polygon
    // (at the editor's screen depth): its summaries and its levels are
    // recomputed in full at every moved frame.
    let big = Drawing {
        curves: vec![big_polygon(Scheme::mlr(3))],
        ..Drawing::default()
    };
    for (name, setup) in [setups[0], setups[2], setups[4]] {
        let mut h = Headless::new(big.clone());
        setup(&mut h.app);
        h.app.settings_mut().show_comb = false;
        for _ in 0..3 {
            h.frame(Vec::new());
        }
        let at = h.start_drag(0, 3);
        let mut k = 0u32;
        g.bench_function(format!("big_100000_{name}_drag"), |b| {
            b.iter(|| {
                k += 1;
                let d = Vec2::new((k as f32 * 0.2).sin() * 6.0, (k as f32 * 0.13).cos() * 4.0);
                black_box(h.frame(vec![Event::PointerMoved(at + d)]))
            });
        });
        eprintln!(
            "frame_analysis/big_100000_{name}: {:?}, summaries computed {}",
            h.app.cache(0).map(|c| c.counts),
            h.app.analysis().summary_count()
        );
    }
    g.finish();
}

fn bench_edit_latency(c: &mut Criterion) {
    let mut g = c.benchmark_group("edit_100000");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .sample_size(20);
    // Screen depth: Auto at a zoom where the control edges (0.0063 units)
    // are 2.5 px, capped by the pair budget (one level, 200,000 pairs); and a
    // fixed 4 levels (1.6 million pairs) to show that the edit does not grow
    // with the refined size.
    let cases = [
        ("mlr3_screen", Scheme::mlr(3), None),
        ("m4pt_screen", Scheme::m4pt(), None),
        ("mlr3_fixed4", Scheme::mlr(3), Some(4)),
    ];
    for (name, scheme, fixed) in cases {
        let mut curve = big_polygon(scheme);
        let levels = fixed.unwrap_or_else(|| resolve_levels(&curve, 400.0));
        let mut cache = CurveCache::default();
        cache.update(&curve, levels);
        eprintln!(
            "edit_100000/{name}: {levels} levels, {} refined pairs (modified and linear each)",
            cache.modified.pnps.len()
        );
        let base = curve.pnps[777];
        let mut k = 0u32;
        // As the editor does it: the edit says which pair it changed.
        g.bench_function(format!("{name}_one_vertex"), |b| {
            b.iter(|| {
                k += 1;
                curve.pnps[777].p = base.p + DVec2::new(f64::from(k % 7) * 0.01, 0.0);
                black_box(cache.update_with(&curve, levels, Change::Pair(777)))
            });
        });
        // Untold: the cache compares every pair to find the changed one.
        g.bench_function(format!("{name}_one_vertex_untold"), |b| {
            b.iter(|| {
                k += 1;
                curve.pnps[777].p = base.p + DVec2::new(f64::from(k % 7) * 0.01, 0.0);
                black_box(cache.update(&curve, levels))
            });
        });
        let counts = cache.counts;
        eprintln!("edit_100000/{name}: {counts:?}");
        g.bench_function(format!("{name}_full"), |b| {
            b.iter_batched(
                CurveCache::default,
                |mut fresh| {
                    fresh.update(&curve, levels);
                    fresh
                },
                BatchSize::LargeInput,
            );
        });
        // A full recompute of a cache that holds the curve already (two
        // pairs moved, so not one pair's update): its memory is reused.
        let mut again = curve.clone();
        let mut cache = CurveCache::default();
        cache.update(&again, levels);
        let (moved, home) = (again.pnps[10].p, again.pnps[20].p);
        let mut flip = false;
        g.bench_function(format!("{name}_full_again"), |b| {
            b.iter(|| {
                flip = !flip;
                let shift = if flip { 1e-4 } else { 0.0 };
                again.pnps[10].p = moved + DVec2::splat(shift);
                again.pnps[20].p = home + DVec2::splat(shift);
                black_box(cache.update(&again, levels))
            })
        });
    }
    // Through the editor: the edit as a drag applies it (a gesture step),
    // then the editor's cache update at the screen-depth zoom (400 physical
    // pixels per unit, reached here through the pixels-per-point factor).
    let drawing = Drawing {
        curves: vec![big_polygon(Scheme::mlr(3))],
        ..Drawing::default()
    };
    let mut app = EditorApp::new(drawing, None, AppOptions::default());
    let ppp = (400.0 / app.camera().points_per_unit) as f32;
    app.update_caches(ppp);
    let base = app.document().curves[0].pnps[777];
    let mut k = 0u32;
    g.bench_function("mlr3_screen_editor_one_vertex", |b| {
        b.iter(|| {
            k += 1;
            let pnp = Pnp {
                p: base.p + DVec2::new(f64::from(k % 7) * 0.01, 0.0),
                n: base.n,
            };
            app.gesture_edit(Edit::SetPnp {
                curve_ix: 0,
                index: 777,
                pnp,
            })
            .unwrap();
            app.update_caches(ppp);
        });
    });
    eprintln!(
        "edit_100000/mlr3_screen_editor: {:?}, {} refined pairs",
        app.cache(0).map(|c| c.counts),
        app.refined(0).map_or(0, <[Pnp]>::len)
    );
    g.finish();
}

fn bench_parallel(c: &mut Criterion) {
    let mut g = c.benchmark_group("full_recompute_50x200");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .sample_size(20);
    let drawing = stress_drawing(50, 200);
    // At the zoom the editor fits the stress drawing to, and at 4× that.
    let fit = Headless::new(drawing.clone()).app.camera().points_per_unit;
    for (name, ppu) in [("fit", fit), ("zoom4", 4.0 * fit)] {
        let levels: Vec<u32> = drawing
            .curves
            .iter()
            .map(|c| resolve_levels(c, ppu))
            .collect();
        eprintln!(
            "full_recompute_50x200/{name}: {ppu:.2} px/unit, levels {:?}",
            &levels[..2]
        );
        bench_parallel_at(&mut g, name, &drawing, &levels);
    }
    g.finish();
}

fn bench_parallel_at(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    drawing: &Drawing,
    levels: &[u32],
) {
    use rayon::prelude::*;
    g.bench_function(format!("{name}_serial"), |b| {
        b.iter(|| {
            let caches: Vec<CurveCache> = drawing
                .curves
                .iter()
                .zip(levels)
                .map(|(c, &l)| {
                    let mut cache = CurveCache::default();
                    cache.update(c, l);
                    cache
                })
                .collect();
            black_box(caches)
        });
    });
    g.bench_function(format!("{name}_rayon"), |b| {
        b.iter(|| {
            let caches: Vec<CurveCache> = drawing
                .curves
                .par_iter()
                .zip(levels)
                .map(|(c, &l)| {
                    let mut cache = CurveCache::default();
                    cache.update(c, l);
                    cache
                })
                .collect();
            black_box(caches)
        });
    });
}

fn status_kib(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// The peak memory of the editor on the stress drawing, idle and dragging,
/// measured first, before any other bench has allocated.
fn report_memory() {
    let before = status_kib("VmHWM:").unwrap_or(0);
    let mut h = Headless::new(stress_drawing(50, 200));
    for _ in 0..100 {
        h.frame(Vec::new());
    }
    let idle = status_kib("VmHWM:").unwrap_or(0);
    let at = h.start_drag(0, 3);
    for k in 0..1000 {
        let d = Vec2::new((k as f32 * 0.2).sin() * 6.0, (k as f32 * 0.13).cos() * 4.0);
        h.frame(vec![Event::PointerMoved(at + d)]);
    }
    let dragged = status_kib("VmHWM:").unwrap_or(0);
    let cache_bytes: usize = (0..h.app.document().curves.len())
        .map(|c| h.app.cache(c).map_or(0, CurveCache::heap_bytes))
        .sum();
    let pairs: usize = (0..h.app.document().curves.len())
        .map(|c| h.app.cache(c).map_or(0, |k| k.modified.pnps.len()))
        .sum();
    let vertices = h.frame(Vec::new());
    eprintln!(
        "memory stress_50x200: peak RSS (VmHWM) {before} KiB at start, {idle} KiB after 100 \
         idle frames, {dragged} KiB after 1000 drag frames; caches hold {} KiB \
         ({pairs} modified refined pairs); one frame tessellates to {vertices} vertices",
        cache_bytes / 1024
    );
}

/// A closed 20-point M4Pt polygon round a wobbly ellipse with Keep normals
/// fair on (issue 28).
fn keep_fair_polygon() -> Drawing {
    let points: Vec<DVec2> = (0..20)
        .map(|k| {
            let a = (k as f64 + 0.3 * (k as f64 * 1.7).sin()) / 20.0 * std::f64::consts::TAU;
            DVec2::new(200.0 * a.cos(), 120.0 * a.sin()) * (1.0 + 0.15 * (k as f64 * 2.3).cos())
        })
        .collect();
    let (normals, _) = pnp_sketch::geom::naive_normals(&points, true, &[]).unwrap_or_default();
    let pnps = points
        .iter()
        .zip(&normals)
        .map(|(&p, &n)| Pnp { p, n })
        .collect();
    let mut curve = Curve::new(true, pnps);
    curve.scheme = Scheme::m4pt();
    curve
        .extra
        .insert(pnp_sketch::app::commands::KEEP_FAIR_KEY.into(), true.into());
    Drawing {
        curves: vec![curve],
        ..Drawing::default()
    }
}

/// Dragging a point of [`keep_fair_polygon`], its neighbourhood's normals
/// re-solved every frame (the 60 fps bar: 16.7 ms a frame); the same drag
/// with Keep normals fair off beside it.
fn bench_keep_fair(c: &mut Criterion) {
    let mut g = c.benchmark_group("frame");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .sample_size(30);
    for (name, keep) in [("keep_fair_20", true), ("keep_fair_20_off", false)] {
        let mut drawing = keep_fair_polygon();
        if !keep {
            drawing.curves[0].extra.clear();
        }
        let mut h = Headless::new(drawing);
        let at = h.start_drag(0, 3);
        let mut k = 0u32;
        g.bench_function(format!("{name}_drag"), |b| {
            b.iter(|| {
                k += 1;
                let d = Vec2::new((k as f32 * 0.2).sin() * 6.0, (k as f32 * 0.13).cos() * 4.0);
                black_box(h.frame(vec![Event::PointerMoved(at + d)]))
            });
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    bench_keep_fair,
    bench_frames,
    bench_background_fit,
    bench_analysis_overlays,
    bench_edit_latency,
    bench_parallel
);

/// `FRAME_BREAKDOWN=1`: where the stress drawing's idle frame goes, layer
/// by layer (UI and tessellation apart), instead of the benches.
fn experiment() {
    let mut h = Headless::new(stress_drawing(50, 200));
    let run = |h: &mut Headless, what: &str| {
        h.frame(Vec::new());
        let mut v = 0;
        let (mut tu, mut tt) = (Duration::ZERO, Duration::ZERO);
        for _ in 0..50 {
            let t = std::time::Instant::now();
            let out = h.run_ui(Vec::new());
            tu += t.elapsed();
            let t = std::time::Instant::now();
            let prims = h.ctx.tessellate(out.shapes, out.pixels_per_point);
            tt += t.elapsed();
            v = prims.len();
        }
        eprintln!(
            "breakdown {what}: {v} prims, ui {:?} tess {:?} per frame",
            tu / 50,
            tt / 50
        );
    };
    run(&mut h, "default");
    h.app.settings_mut().show_comb = true;
    run(&mut h, "combs");
    h.app.settings_mut().show_comparison = false;
    run(&mut h, "combs, no linear");
    h.app.settings_mut().show_comparison = true;
    h.app.settings_mut().show_comb = false;
    h.app.settings_mut().show_comparison = false;
    run(&mut h, "no linear");
    h.app.settings_mut().show_control_normals = false;
    run(&mut h, "no linear, no normals");
    h.app.settings_mut().show_control_polygon = false;
    run(&mut h, "no linear, no normals, no polygon");
    h.app.settings_mut().show_grid = false;
    run(&mut h, "and no grid");
}

/// `FRAME_INTERLEAVED=1`: idle frames of the stress drawing without and with
/// the combs and the plot (`=combs`, `=plot`: one alone), interleaved frame
/// by frame, minimum and median of each (robust to the load of a shared
/// machine), and the vertices a frame of each.
fn interleaved() {
    let mut plain = Headless::new(stress_drawing(50, 200));
    let mut with = Headless::new(stress_drawing(50, 200));
    // `FRAME_INTERLEAVED=combs` or `=plot`: one of them alone.
    let what = std::env::var("FRAME_INTERLEAVED").unwrap_or_default();
    if what != "plot" {
        with.app.settings_mut().show_comb = true;
    }
    if what != "combs" {
        with.app.open_bottom_panel(BottomTab::Plot);
    }
    for _ in 0..5 {
        with.frame(Vec::new());
        plain.frame(Vec::new());
    }
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for _ in 0..200 {
        let t = std::time::Instant::now();
        black_box(plain.frame(Vec::new()));
        a.push(t.elapsed());
        let t = std::time::Instant::now();
        black_box(with.frame(Vec::new()));
        b.push(t.elapsed());
    }
    a.sort();
    b.sort();
    eprintln!(
        "vertices a frame: plain {}, with {}",
        plain.frame(Vec::new()),
        with.frame(Vec::new())
    );
    eprintln!(
        "interleaved stress_50x200 idle ({what}): plain min {:?} median {:?}; with min {:?} median {:?}; ratio min {:.2} median {:.2}",
        a[0],
        a[100],
        b[0],
        b[100],
        b[0].as_secs_f64() / a[0].as_secs_f64(),
        b[100].as_secs_f64() / a[100].as_secs_f64()
    );
}

fn main() {
    if let Some(n) = std::env::var("FRAME_DRAG")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        drag_frames(n);
        return;
    }
    if std::env::var("FRAME_INTERLEAVED").is_ok() {
        interleaved();
        return;
    }
    if std::env::var("FRAME_COUNT").is_ok() {
        count_kinds();
        return;
    }
    if std::env::var("FRAME_BREAKDOWN").is_ok() {
        experiment();
        return;
    }
    if std::env::var("FRAME_FAIR").is_ok() {
        let mut c = Criterion::default().configure_from_args();
        bench_keep_fair(&mut c);
        c.final_summary();
        return;
    }
    report_memory();
    benches();
    Criterion::default().configure_from_args().final_summary();
}

/// `FRAME_COUNT=1`: what the stress drawing's idle frame tessellates to, by
/// shape kind (each shape tessellated alone), without and with the combs.
fn count_kinds() {
    use std::collections::BTreeMap;
    for combs in [false, true] {
        let mut h = Headless::new(stress_drawing(50, 200));
        h.app.settings_mut().show_comb = combs;
        for _ in 0..3 {
            h.frame(Vec::new());
        }
        let out = h.run_ui(Vec::new());
        fn walk(s: egui::Shape, out: &mut Vec<egui::Shape>) {
            match s {
                egui::Shape::Vec(v) => v.into_iter().for_each(|s| walk(s, out)),
                s => out.push(s),
            }
        }
        let mut kinds: BTreeMap<String, (usize, usize, usize)> = BTreeMap::new();
        for c in out.shapes {
            let clip = c.clip_rect;
            let tr = c.transform_after_tessellation;
            let mut v = Vec::new();
            walk(c.shape, &mut v);
            for s in v {
                let key = match &s {
                    egui::Shape::LineSegment { stroke, .. } => format!("segment w{}", stroke.width),
                    egui::Shape::Path(p) => format!("path w{} closed {}", p.stroke.width, p.closed),
                    egui::Shape::Circle(c) => format!("circle r{}", c.radius),
                    egui::Shape::Mesh(_) => "mesh".into(),
                    egui::Shape::Text(_) => "text".into(),
                    egui::Shape::Rect(_) => "rect".into(),
                    other => format!("{:?}", std::mem::discriminant(other)),
                };
                let prims = h.ctx.tessellate(
                    vec![egui::epaint::ClippedShape {
                        clip_rect: clip,
                        shape: s,
                        transform_after_tessellation: tr,
                    }],
                    out.pixels_per_point,
                );
                let nv: usize = prims
                    .iter()
                    .map(|p| match &p.primitive {
                        egui::epaint::Primitive::Mesh(m) => m.vertices.len(),
                        egui::epaint::Primitive::Callback(_) => 0,
                    })
                    .sum();
                let e = kinds.entry(key).or_default();
                e.0 += 1;
                e.2 += nv;
            }
        }
        eprintln!("combs {combs}:");
        for (k, (n, _, v)) in kinds {
            eprintln!("  {k}: {n} shapes, {v} vertices");
        }
    }
}

/// `FRAME_DRAG=N`: N drag frames of the 100,000-vertex polygon (MLR m = 3),
/// each timed alone (`FRAME_GAP_MS=16`: with 16 ms between them, as a
/// window's frames come); prints the minimum and median frame, the
/// vertices a frame tessellates to and the page faults a frame.
fn drag_frames(n: usize) {
    let minflt = || minor_faults().unwrap_or(0);
    let drawing = Drawing {
        curves: vec![big_polygon(Scheme::mlr(3))],
        ..Drawing::default()
    };
    let gap: u64 = std::env::var("FRAME_GAP_MS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let mut h = Headless::new(drawing);
    let at = h.start_drag(0, 3);
    let mut times = Vec::with_capacity(n);
    let mut verts = 0;
    let f0 = minflt();
    for k in 0..n {
        let t = std::time::Instant::now();
        verts = h.frame(vec![Event::PointerMoved(at + wobble(k as u32))]);
        times.push(t.elapsed().as_secs_f64() * 1e3);
        std::thread::sleep(std::time::Duration::from_millis(gap));
    }
    let faults = (minflt() - f0) as f64 / n as f64;
    times.sort_by(f64::total_cmp);
    println!(
        "drag big_100000: min {:.3} ms, median {:.3} ms, {verts} vertices, {faults:.0} faults a frame",
        times[0],
        times[n / 2]
    );
}
