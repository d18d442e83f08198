//! The editor's scheme pickers driven by their labels, as a user would
//! (egui_kittest, no GPU): every scheme of `SchemeKind::ALL` through the
//! own-scheme picker (those a curve may have) and the comparison picker
//! (all of them), each m slider over its range; the comparison's dashed
//! curve, its undo and its save and load; the side-by-side panes' labels
//! and fit; and N with each normals method.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use egui::accesskit::Role;
use egui::{Key, Modifiers, Rect};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use pnp_sketch::app::{AppOptions, EditorApp};
use pnp_sketch::drawing::{Curve, Drawing, Levels};
use pnp_sketch::geom::{self, DVec2, NormalsMethod, Pnp, Scheme, SchemeKind};

fn harness(app: EditorApp) -> Harness<'static, EditorApp> {
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui), app);
    h.run();
    h
}

/// An open wavy polygon, wide and flat, at fixed levels, unit normals
/// leaning left and right so that every scheme draws it differently.
fn wavy() -> Drawing {
    let pnps = (0..6)
        .map(|i| {
            let x = f64::from(i) * 2.0;
            let y = if i % 2 == 0 { 0.0 } else { 0.6 };
            Pnp::new(
                DVec2::new(x, y),
                DVec2::new(0.2 * f64::from(i % 3) - 0.2, 1.0),
            )
            .unwrap()
        })
        .collect();
    let mut c = Curve::new(false, pnps);
    c.levels = Levels::Fixed(3);
    Drawing {
        curves: vec![c],
        ..Drawing::default()
    }
}

fn press(h: &mut Harness<'_, EditorApp>, key: Key) {
    h.key_press(key);
    h.run();
}

fn undo(h: &mut Harness<'_, EditorApp>) {
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
}

/// Opens the combo box labelled `combo` and clicks its entry `entry`.
/// Panics (failing the test) when the entry is not there.
fn pick(h: &mut Harness<'_, EditorApp>, combo: &str, entry: &str) {
    h.get_by_role_and_label(Role::ComboBox, combo).click();
    h.run();
    let node = h
        .query_all_by_label(entry)
        .find(|n| n.accesskit_node().role() != Role::ComboBox)
        .unwrap_or_else(|| panic!("the {combo:?} picker has no entry {entry:?}"));
    node.click();
    h.run();
}

/// Whether the combo box labelled `combo` offers `entry` (it is closed
/// again after looking).
fn offers(h: &mut Harness<'_, EditorApp>, combo: &str, entry: &str) -> bool {
    h.get_by_role_and_label(Role::ComboBox, combo).click();
    h.run();
    let found = h
        .query_all_by_label(entry)
        .any(|n| n.accesskit_node().role() != Role::ComboBox);
    h.key_press(Key::Escape);
    h.run();
    found
}

/// Sets the slider `label` to `m`, after checking that its range is `range`.
fn slide(h: &mut Harness<'_, EditorApp>, label: &str, m: u32, range: (u32, u32)) {
    let slider = h.get_by_role_and_label(Role::Slider, label);
    let node = slider.accesskit_node();
    assert_eq!(
        node.min_numeric_value(),
        Some(f64::from(range.0)),
        "{label}"
    );
    assert_eq!(
        node.max_numeric_value(),
        Some(f64::from(range.1)),
        "{label}"
    );
    slider.set_value_accesskit(f64::from(m));
    h.run();
}

fn curve(h: &Harness<'_, EditorApp>) -> Curve {
    h.state().document().curves[0].clone()
}

/// The editor's dashed (comparison) curve is a fresh refinement by `scheme`.
fn assert_comparison_is(h: &Harness<'_, EditorApp>, scheme: Scheme) {
    let c = curve(h);
    assert_eq!(c.comparison_scheme(), scheme);
    let levels = h.state().cache(0).unwrap().comparison.levels;
    assert_eq!(levels, 3);
    let want = geom::refine(geom::Polygon::new(&c.pnps, c.closed), scheme, levels)
        .unwrap()
        .pnps;
    assert_eq!(
        h.state().refined_comparison(0).unwrap(),
        want.as_slice(),
        "{scheme}"
    );
}

#[test]
fn every_own_scheme_is_in_the_scheme_picker_with_its_m_range() {
    let mut h = harness(EditorApp::new(wavy(), None, AppOptions::default()));
    for kind in SchemeKind::ALL {
        let info = kind.info();
        if !info.own {
            assert!(
                !offers(&mut h, "Scheme", info.label),
                "{} is not a curve's own scheme",
                info.label
            );
            continue;
        }
        pick(&mut h, "Scheme", info.label);
        let c = curve(&h);
        assert_eq!(c.scheme.kind(), kind, "{}", info.label);
        let schemes: Vec<Scheme> = match info.m_range.clone() {
            Some(range) => {
                let (lo, hi) = (*range.start(), *range.end());
                for m in [hi, lo, 2] {
                    slide(&mut h, "m", m, (lo, hi));
                    assert_eq!(curve(&h).scheme, kind.scheme(m));
                }
                vec![kind.scheme(2)]
            }
            None => {
                assert!(h.query_by_role_and_label(Role::Slider, "m").is_none());
                vec![kind.scheme(0)]
            }
        };
        let c = curve(&h);
        assert_eq!(c.scheme, schemes[0]);
        let levels = h.state().cache(0).unwrap().modified.levels;
        let want = geom::refine(geom::Polygon::new(&c.pnps, c.closed), c.scheme, levels)
            .unwrap()
            .pnps;
        assert_eq!(h.state().refined(0).unwrap(), want.as_slice());
        // The comparison follows as the twin.
        assert_comparison_is(&h, c.scheme.twin());
    }
}

#[test]
fn every_scheme_is_a_comparison_with_its_m_range_and_undo() {
    let mut h = harness(EditorApp::new(wavy(), None, AppOptions::default()));
    assert_comparison_is(&h, Scheme::Llr { m: 3 });
    let mut previous = curve(&h).comparison;
    for kind in SchemeKind::ALL {
        let info = kind.info();
        let before = h.state().refined_comparison(0).unwrap().to_vec();
        pick(&mut h, "Compare", info.label);
        let c = curve(&h);
        assert_eq!(c.comparison.map(Scheme::kind), Some(kind), "{}", info.label);
        assert_comparison_is(&h, c.comparison_scheme());
        if let Some(range) = info.m_range.clone() {
            let (lo, hi) = (*range.start(), *range.end());
            for m in [hi, lo, 5] {
                slide(&mut h, "Compare", m, (lo, hi));
                assert_comparison_is(&h, kind.scheme(m));
            }
        } else {
            assert!(h.query_by_role_and_label(Role::Slider, "Compare").is_none());
        }
        // The dashed curve changed with the choice.
        assert_ne!(h.state().refined_comparison(0).unwrap(), before.as_slice());
        // Undo steps back through the slider moves to the previous choice,
        // one edit each; redo comes back.
        let now = curve(&h).comparison;
        let steps = if info.m_range.is_some() { 4 } else { 1 };
        for _ in 0..steps {
            undo(&mut h);
        }
        assert_eq!(curve(&h).comparison, previous, "{}", info.label);
        assert_eq!(h.state().refined_comparison(0).unwrap(), before.as_slice());
        for _ in 0..steps {
            h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
            h.run();
        }
        assert_eq!(curve(&h).comparison, now);
        previous = now;
    }
    // Back to the twin, which then follows the own scheme.
    pick(&mut h, "Compare", "Twin");
    assert_eq!(curve(&h).comparison, None);
    pick(&mut h, "Scheme", "M4Pt");
    assert_comparison_is(&h, Scheme::L4pt);
}

#[test]
fn the_comparison_survives_save_and_load() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["c.json", "c.obj"] {
        let file = dir.path().join(name);
        let mut h = harness(EditorApp::new(
            wavy(),
            Some(file.clone()),
            AppOptions::default(),
        ));
        pick(&mut h, "Compare", "MLR");
        slide(&mut h, "Compare", 6, (1, 8));
        h.key_press_modifiers(Modifiers::COMMAND, Key::S);
        h.run();
        assert!(!h.state().is_dirty());
        let loaded = pnp_sketch::format::load_path(&file).unwrap();
        assert_eq!(loaded.curves[0].comparison, Some(Scheme::mlr(6)), "{name}");
        let h = harness(EditorApp::new(loaded, Some(file), AppOptions::default()));
        assert_comparison_is(&h, Scheme::mlr(6));
    }
}

/// Whether every point of `pnps` lies inside `vp` on screen.
fn inside(h: &Harness<'_, EditorApp>, vp: Rect, pnps: &[Pnp]) -> bool {
    let cam = *h.state().camera();
    pnps.iter()
        .all(|q| vp.contains(cam.screen_from_canvas(vp, q.p)))
}

#[test]
fn side_by_side_panes_name_their_schemes_and_fit_their_content() {
    let mut h = harness(EditorApp::new(wavy(), None, AppOptions::default()));
    let modified = h.state().refined(0).unwrap().to_vec();
    press(&mut h, Key::B);
    let vps = h.state().view().viewports_screen.clone();
    assert_eq!(vps.len(), 2);
    h.get_by_label("MLR m=3");
    h.get_by_label("LLR m=3");
    // Each pane shows all of its curve (the wide polygon, fitted to the
    // whole canvas before, would overflow the half).
    assert!(inside(&h, vps[0], &modified));
    assert!(inside(&h, vps[1], h.state().refined_comparison(0).unwrap()));
    assert!(inside(&h, vps[0], &curve(&h).pnps));
    // MLR m=2 against MLR m=4.
    slide(&mut h, "m", 2, (1, 8));
    pick(&mut h, "Compare", "MLR");
    slide(&mut h, "Compare", 4, (1, 8));
    h.get_by_label("MLR m=2");
    h.get_by_label("MLR m=4");
    assert!(h.query_by_label("LLR m=3").is_none());
    // Leaving and entering again fits again.
    press(&mut h, Key::B);
    press(&mut h, Key::B);
    let vps = h.state().view().viewports_screen.clone();
    assert!(inside(&h, vps[0], h.state().refined(0).unwrap()));
    assert!(inside(&h, vps[1], h.state().refined_comparison(0).unwrap()));
}

/// Seven points on a circle, unevenly spaced, where the three methods
/// differ.
fn uneven_circle() -> Drawing {
    let pnps = [0.0, 0.3, 1.1, 1.5, 2.6, 3.3, 4.8]
        .iter()
        .map(|&a| Pnp {
            p: DVec2::new(1.0, 2.0) + 3.0 * DVec2::from_angle(a),
            n: DVec2::X,
        })
        .collect();
    Drawing {
        curves: vec![Curve::new(true, pnps)],
        ..Drawing::default()
    }
}

#[test]
fn n_applies_the_picked_normals_method() {
    let mut h = harness(EditorApp::new(uneven_circle(), None, AppOptions::default()));
    let points: Vec<DVec2> = curve(&h).pnps.iter().map(|q| q.p).collect();
    let normals =
        |h: &Harness<'_, EditorApp>| -> Vec<DVec2> { curve(h).pnps.iter().map(|q| q.n).collect() };
    // Naive by default.
    press(&mut h, Key::N);
    assert_eq!(
        normals(&h),
        geom::initial_normals(&points, true, &[], NormalsMethod::Naive)
            .unwrap()
            .0
    );
    let mut seen = Vec::new();
    for method in [
        NormalsMethod::Circle,
        NormalsMethod::Average,
        NormalsMethod::Naive,
    ] {
        pick(&mut h, "Normals", method.name());
        press(&mut h, Key::N);
        let got = normals(&h);
        assert_eq!(
            got,
            geom::initial_normals(&points, true, &[], method).unwrap().0,
            "{method:?}"
        );
        seen.push(got);
        // One undo step brings the previous normals back.
        undo(&mut h);
        assert_ne!(normals(&h), seen[seen.len() - 1]);
        h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
        h.run();
    }
    // Circle normals are radial here; the three differ.
    for (p, n) in points.iter().zip(&seen[0]) {
        assert!((*n - (*p - DVec2::new(1.0, 2.0)) / 3.0).length() < 1e-12);
    }
    assert_ne!(seen[0], seen[1]);
    assert_ne!(seen[1], seen[2]);
    // The help line says so.
    press(&mut h, Key::F1);
    assert!(
        h.query_all_by_label_contains("naive, average or circle")
            .next()
            .is_some()
    );
}

/// The Average row: offered for MLR and M4Pt, with every average, and not
/// for DS4Pt; picking the normal-consistent one is one edit (undone by one
/// undo) that the drawn curve follows, survives a change of m and of
/// scheme between MLR and M4Pt, and is saved with the file (JSON and OBJ).
#[test]
fn the_average_picker_sets_the_curves_average() {
    use pnp_sketch::geom::Average;
    let dir = tempfile::tempdir().unwrap();
    for name in ["a.json", "a.obj"] {
        let file = dir.path().join(name);
        let mut h = harness(EditorApp::new(
            wavy(),
            Some(file.clone()),
            AppOptions::default(),
        ));
        h.get_by_role_and_label(Role::ComboBox, "Average").click();
        h.run();
        for average in Average::ALL {
            let label = average.info().label;
            assert!(
                h.query_all_by_label(label)
                    .any(|n| n.accesskit_node().role() != Role::ComboBox),
                "{label}"
            );
        }
        h.get_by_role_and_label(Role::ComboBox, "Average").click();
        h.run();
        pick(&mut h, "Average", "normal-consistent");
        let nc = Scheme::mlr(3).with_average(Average::NormalConsistent);
        assert_eq!(curve(&h).scheme, nc);
        let c = curve(&h);
        let want = geom::refine(geom::Polygon::new(&c.pnps, c.closed), nc, 3)
            .unwrap()
            .pnps;
        assert_eq!(h.state().refined(0).unwrap(), want.as_slice());
        undo(&mut h);
        assert_eq!(curve(&h).scheme, Scheme::mlr(3));
        pick(&mut h, "Average", "normal-consistent");
        slide(&mut h, "m", 5, (1, 8));
        assert_eq!(
            curve(&h).scheme,
            nc.kind().scheme(5).with_average(Average::NormalConsistent)
        );
        pick(&mut h, "Scheme", "M4Pt");
        let m4pt_nc = Scheme::m4pt().with_average(Average::NormalConsistent);
        assert_eq!(curve(&h).scheme, m4pt_nc);
        pick(&mut h, "Scheme", "DS4Pt");
        assert!(
            h.query_by_role_and_label(Role::ComboBox, "Average")
                .is_none()
        );
        undo(&mut h);
        assert_eq!(curve(&h).scheme, m4pt_nc);
        h.key_press_modifiers(Modifiers::COMMAND, Key::S);
        h.run();
        let loaded = pnp_sketch::format::load_path(&file).unwrap();
        assert_eq!(loaded.curves[0].scheme, m4pt_nc, "{name}");
    }
}
