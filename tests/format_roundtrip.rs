//! Round trips exact to the bit: JSON → drawing → JSON, the SVG-embedded
//! document, and OBJ export → import. The one change a writer makes is that
//! `-0.0` comes back as `0.0`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use serde_json::{Map, Value};

use pnp_sketch::drawing::{Curve, Drawing, Levels};
use pnp_sketch::format::{
    from_json_str, from_obj_str, from_svg_str, to_json_string, to_obj_string,
};
use pnp_sketch::geom::{Corner, DVec2, Pnp, Scheme};
use pnp_sketch::render::{Layers, RenderOptions, Size, render_svg};

/// Whether `b` is `a` read back from a file: every `f64` compared by its bits
/// (so that `-0.0` and `0.0` differ), except that a `-0.0` of `a` must come
/// back as `0.0` (the writers write it so).
fn same_bits(a: &Drawing, b: &Drawing) -> bool {
    let written = |x: f64| if x == 0.0 { 0.0 } else { x };
    let bits = |q: &Pnp| [q.p.x, q.p.y, q.n.x, q.n.y].map(|x| written(x).to_bits());
    a.extra == b.extra
        && a.curves.len() == b.curves.len()
        && a.curves.iter().zip(&b.curves).all(|(c, d)| {
            c.name == d.name
                && c.closed == d.closed
                && c.scheme == d.scheme
                && c.comparison == d.comparison
                && c.levels == d.levels
                && c.corners.len() == d.corners.len()
                && c.corners.iter().zip(&d.corners).all(|(k, l)| {
                    k.index == l.index
                        && k.out.to_array().map(|x| written(x).to_bits())
                            == l.out.to_array().map(|x| x.to_bits())
                })
                && c.extra == d.extra
                && c.pnps.len() == d.pnps.len()
                && c.pnps.iter().zip(&d.pnps).all(|(p, q)| bits(p) == bits(q))
                && d.pnps.iter().all(|q| {
                    [q.p.x, q.p.y, q.n.x, q.n.y]
                        .iter()
                        .all(|x| !(*x == 0.0 && x.is_sign_negative()))
                })
        })
}

/// Any finite `f64`: normal, subnormal, zero of either sign, huge or tiny.
fn coord() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
        -1e3..1e3f64,
        (-1000i32..1000).prop_map(f64::from),
    ]
}

/// A unit normal as `Pnp::new` would make it, from any direction.
fn normal() -> impl Strategy<Value = DVec2> {
    prop_oneof![
        (-10.0..10.0f64).prop_map(DVec2::from_angle),
        (coord(), coord()).prop_filter_map("zero", |(x, y)| {
            Pnp::new(DVec2::ZERO, DVec2::new(x, y)).ok().map(|q| q.n)
        }),
        Just(DVec2::Y),
        Just(DVec2::new(-0.0, -1.0)),
    ]
}

fn json_value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        coord().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        "[a-z<>&\"\\\\ é]{0,6}".prop_map(Value::String),
    ];
    leaf.prop_recursive(3, 16, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(Value::Array),
            prop::collection::vec(("[a-z]{1,4}", inner), 0..4)
                .prop_map(|kv| Value::Object(kv.into_iter().collect())),
        ]
    })
}

fn extra(reserved: &'static [&'static str]) -> impl Strategy<Value = Map<String, Value>> {
    prop::collection::vec(("x_[a-z]{1,5}", json_value()), 0..3).prop_map(move |kv| {
        kv.into_iter()
            .filter(|(k, _)| !reserved.contains(&k.as_str()))
            .collect()
    })
}

/// Any scheme a curve may have as its own, every `m`.
fn own_scheme() -> impl Strategy<Value = Scheme> {
    prop::sample::select(
        Scheme::every(8)
            .into_iter()
            .filter(|s| s.info().own)
            .collect::<Vec<_>>(),
    )
}

/// No comparison scheme (the twin), or any scheme, every `m`.
fn comparison() -> impl Strategy<Value = Option<Scheme>> {
    prop::option::of(prop::sample::select(Scheme::every(8)))
}

fn curve(range: impl Strategy<Value = f64> + Clone + 'static) -> impl Strategy<Value = Curve> {
    (
        "[a-zA-Z0-9 _<>&\"'\\\\é-]{0,10}",
        any::<bool>(),
        prop::collection::vec(((range.clone(), range), normal()), 0..12),
        (own_scheme(), comparison()),
        prop_oneof![Just(Levels::Auto), (0u32..30).prop_map(Levels::Fixed)],
        (
            extra(&[]),
            prop::collection::vec((any::<bool>(), normal()), 12),
        ),
    )
        .prop_map(
            |(name, closed, pairs, (scheme, comparison), levels, (extra, flags))| {
                let n = pairs.len();
                // A corner wherever its flag is set and a corner may be.
                let corners = flags
                    .into_iter()
                    .enumerate()
                    .filter(|&(i, (flag, _))| flag && i < n && (closed || (i > 0 && i + 1 < n)))
                    .map(|(index, (_, out))| Corner { index, out })
                    .collect();
                Curve {
                    name,
                    closed,
                    pnps: pairs
                        .into_iter()
                        .map(|((x, y), n)| Pnp {
                            p: DVec2::new(x, y),
                            n,
                        })
                        .collect(),
                    corners,
                    scheme,
                    comparison,
                    levels,
                    extra,
                }
            },
        )
}

fn drawing() -> impl Strategy<Value = Drawing> {
    (prop::collection::vec(curve(coord()), 0..4), extra(&[]))
        .prop_map(|(curves, extra)| Drawing { curves, extra })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn json_round_trip_is_exact(d in drawing()) {
        let text = to_json_string(&d);
        let back = from_json_str(&text, "r.json").unwrap();
        prop_assert!(same_bits(&d, &back), "{text}");
        // And the text is a fixed point.
        prop_assert_eq!(to_json_string(&back), text);
    }

    #[test]
    fn svg_embedded_document_round_trip_is_exact(
        curves in prop::collection::vec(curve(-1e4..1e4f64), 0..3),
        extra in extra(&[]),
    ) {
        let d = Drawing { curves, extra };
        let options = RenderOptions {
            size: Size::Pixels { width: 64, height: 48 },
            layers: Layers { comparison: true, control_normals: true, refined_normals: true, ..Layers::default() },
            // Small budgets keep the debug build quick; the document is
            // embedded whatever gets drawn.
            auto_budget: 4096,
            max_pairs: 4096,
            ..RenderOptions::default()
        };
        let svg = render_svg(&d, &options).unwrap();
        let back = from_svg_str(&svg, "r.svg").unwrap();
        prop_assert!(same_bits(&d, &back));
    }

    #[test]
    fn obj_round_trip_is_exact(
        curves in prop::collection::vec(
            (
                "[a-zA-Z0-9_]{0,8}",
                any::<bool>(),
                prop::collection::vec(((coord(), coord()), normal()), 1..12),
                (0u32..=8, prop::option::of(0u32..12), any::<bool>()),
                (comparison(), prop::collection::vec((any::<bool>(), normal()), 12)),
            ),
            0..4,
        )
    ) {
        let d = Drawing {
            curves: curves
                .into_iter()
                .map(|(name, closed, pairs, (m, levels, repeat_first), (comparison, flags))| {
                    let mut pnps: Vec<Pnp> = pairs
                        .into_iter()
                        .map(|((x, y), n)| Pnp { p: DVec2::new(x, y), n })
                        .collect();
                    // Ends that coincide (the settings line keeps such an
                    // open curve open).
                    if repeat_first && pnps.len() >= 2 {
                        let last = pnps.len() - 1;
                        pnps[last].p = pnps[0].p;
                    }
                    let mut c = Curve::new(closed, pnps);
                    c.name = name;
                    c.scheme = if m == 0 { Scheme::m4pt() } else { Scheme::mlr(m) };
                    c.levels = levels.map_or(Levels::Auto, Levels::Fixed);
                    c.comparison = comparison;
                    let n = c.pnps.len();
                    c.corners = flags
                        .into_iter()
                        .enumerate()
                        .filter(|&(i, (flag, _))| flag && i < n && (closed || (i > 0 && i + 1 < n)))
                        .map(|(index, (_, out))| Corner { index, out })
                        .collect();
                    c
                })
                .collect(),
            ..Drawing::default()
        };
        let text = to_obj_string(&d);
        let back = from_obj_str(&text, "r.obj").unwrap();
        prop_assert!(same_bits(&d, &back), "{text}");
    }
}

#[test]
fn extreme_numbers_survive() {
    let pnps = [
        (f64::MAX, f64::MIN_POSITIVE),
        (-0.0, 5e-324),
        (0.1 + 0.2, -1e300),
        (123_456_789.123_456_79, 1.0 / 3.0),
    ]
    .map(|(x, y)| Pnp {
        p: DVec2::new(x, y),
        n: DVec2::from_angle(x.abs().ln_1p()),
    })
    .to_vec();
    let d = Drawing {
        curves: vec![Curve::new(false, pnps)],
        ..Drawing::default()
    };
    let back = from_json_str(&to_json_string(&d), "x.json").unwrap();
    assert!(same_bits(&d, &back));
    let back = from_obj_str(&to_obj_string(&d), "x.obj").unwrap();
    assert!(same_bits(&d, &back));
}
