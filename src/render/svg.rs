//! The SVG painter: the same scene as the PNG, as vector paths in layers.

use std::fmt::Write;

use super::{Scene, style};
use crate::doc::Drawing;
use crate::format::{SVG_METADATA_ID, to_json_string, xml_escape_text};
use crate::geom::Pnp;

/// A pixel coordinate with at most 3 decimals, without trailing zeros.
fn num(x: f64) -> String {
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

impl Scene {
    /// The background image as an `<image id="background-image">` with the
    /// picture embedded as a PNG data URL (so the SVG stands alone); `None`
    /// when it cannot be placed or encoded.
    fn background_element(&self, bg: &super::BackgroundImage) -> Option<String> {
        use base64::Engine as _;
        let k = bg.placement.scale * self.frame.pixels_per_unit;
        let top_left = self
            .frame
            .pixel_from_canvas(glam::DVec2::new(bg.placement.x, bg.placement.y));
        let (w, h) = (
            f64::from(bg.image.width()) * k,
            f64::from(bg.image.height()) * k,
        );
        if !(top_left.is_finite() && w.is_finite() && h.is_finite() && k > 0.0) {
            return None;
        }
        let mut png = Vec::new();
        bg.image
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .ok()?;
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        Some(format!(
            "<image id=\"background-image\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" \
             preserveAspectRatio=\"none\" opacity=\"{}\" href=\"data:image/png;base64,{data}\"/>\n",
            num(top_left.x),
            num(top_left.y),
            num(w),
            num(h),
            num(bg.placement.opacity.clamp(0.0, 1.0)),
        ))
    }

    fn path_data(&self, pnps: &[Pnp], closed: bool) -> Option<String> {
        if pnps.len() < 2 {
            return None;
        }
        let mut d = String::with_capacity(pnps.len() * 16);
        for (i, q) in pnps.iter().enumerate() {
            let p = self.frame.pixel_from_canvas(q.p);
            if !p.is_finite() {
                return None;
            }
            let _ = write!(
                d,
                "{}{} {}",
                if i == 0 { "M" } else { " L" },
                num(p.x),
                num(p.y)
            );
        }
        if closed {
            d.push_str(" Z");
        }
        Some(d)
    }

    fn normals_data(&self, pnps: &[Pnp], length: f64, stride: usize) -> String {
        let mut d = String::new();
        for q in pnps.iter().step_by(stride.max(1)) {
            let p = self.frame.pixel_from_canvas(q.p);
            let e = p + super::Frame::pixel_dir_from_canvas(q.n) * length;
            if p.is_finite() && e.is_finite() {
                if !d.is_empty() {
                    d.push(' ');
                }
                let _ = write!(d, "M{} {} L{} {}", num(p.x), num(p.y), num(e.x), num(e.y));
            }
        }
        d
    }

    /// The scene as an SVG document, with `source` (the drawing it was made
    /// from) embedded as v1 JSON in `<metadata id="pnp-sketch-document">`.
    ///
    /// Layers are `<g>` elements with the ids `control-polygons`,
    /// `linear-curves`, `modified-curves`, `refined-normals`,
    /// `control-normals` and `control-points`, present when enabled; each
    /// curve's path has an id such as `modified-2`.
    #[must_use]
    pub fn to_svg(&self, source: &Drawing) -> String {
        let (w, h) = (self.frame.width, self.frame.height);
        let s = self.scale();
        let layers = self.options.layers;
        let mut out = String::new();
        let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let rendering = if self.options.antialias {
            ""
        } else {
            r#" shape-rendering="crispEdges""#
        };
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}"{rendering}>"#
        );
        let _ = writeln!(out, "<title>pnp-sketch drawing</title>");
        let _ = writeln!(
            out,
            "<metadata id=\"{SVG_METADATA_ID}\">{}</metadata>",
            xml_escape_text(&to_json_string(source))
        );
        if !self.options.transparent {
            let _ = writeln!(
                out,
                r##"<rect id="background" width="{w}" height="{h}" fill="#ffffff"/>"##
            );
        }
        if layers.background
            && let Some(bg) = &self.options.background
            && let Some(element) = self.background_element(bg)
        {
            out.push_str(&element);
        }
        let group = |out: &mut String, id: &str, attrs: String, body: String| {
            if !body.is_empty() {
                let _ = writeln!(out, "<g id=\"{id}\" {attrs}>\n{body}</g>");
            }
        };
        let round = r#"fill="none" stroke-linecap="round" stroke-linejoin="round""#;
        if layers.control_polygon {
            let mut body = String::new();
            for c in &self.curves {
                if let Some(d) = self.path_data(&c.control, c.closed) {
                    let _ = writeln!(body, "<path id=\"control-{}\" d=\"{d}\"/>", c.index);
                }
            }
            group(
                &mut out,
                "control-polygons",
                format!(
                    r#"{round} stroke="{}" stroke-width="{}""#,
                    style::hex(style::CONTROL),
                    num(style::CONTROL_WIDTH * s)
                ),
                body,
            );
        }
        if layers.linear {
            let mut body = String::new();
            for c in &self.curves {
                if let Some(d) = c
                    .linear
                    .as_deref()
                    .and_then(|l| self.path_data(l, c.closed))
                {
                    let colour = style::hex(style::CURVES[c.index % style::CURVES.len()]);
                    let _ = writeln!(
                        body,
                        "<path id=\"linear-{}\" stroke=\"{colour}\" d=\"{d}\"/>",
                        c.index
                    );
                }
            }
            group(
                &mut out,
                "linear-curves",
                format!(
                    r#"fill="none" stroke-linejoin="round" stroke-width="{}" stroke-dasharray="{} {}" stroke-opacity="{}""#,
                    num(style::LINEAR_WIDTH * s),
                    num(style::DASH[0] * s),
                    num(style::DASH[1] * s),
                    style::LINEAR_ALPHA
                ),
                body,
            );
        }
        if layers.modified {
            let mut body = String::new();
            for c in &self.curves {
                if let Some(d) = c
                    .modified
                    .as_deref()
                    .and_then(|m| self.path_data(m, c.closed))
                {
                    let colour = style::hex(style::CURVES[c.index % style::CURVES.len()]);
                    let _ = writeln!(
                        body,
                        "<path id=\"modified-{}\" stroke=\"{colour}\" d=\"{d}\"/>",
                        c.index
                    );
                }
            }
            group(
                &mut out,
                "modified-curves",
                format!(r#"{round} stroke-width="{}""#, num(style::CURVE_WIDTH * s)),
                body,
            );
        }
        if layers.refined_normals {
            let mut body = String::new();
            for c in &self.curves {
                if let Some(m) = c.modified.as_deref() {
                    let d = self.normals_data(
                        m,
                        style::REFINED_NORMAL_LENGTH * s,
                        self.refined_normal_stride(m),
                    );
                    if !d.is_empty() {
                        let colour = style::hex(style::CURVES[c.index % style::CURVES.len()]);
                        let _ = writeln!(
                            body,
                            "<path id=\"refined-normals-{}\" stroke=\"{colour}\" d=\"{d}\"/>",
                            c.index
                        );
                    }
                }
            }
            group(
                &mut out,
                "refined-normals",
                format!(
                    r#"{round} stroke-width="{}" stroke-opacity="{}""#,
                    num(style::REFINED_NORMAL_WIDTH * s),
                    style::REFINED_NORMAL_ALPHA
                ),
                body,
            );
        }
        if layers.control_normals {
            let mut body = String::new();
            for c in &self.curves {
                let d = self.normals_data(&c.control, style::NORMAL_LENGTH * s, 1);
                if !d.is_empty() {
                    let _ = writeln!(body, "<path id=\"control-normals-{}\" d=\"{d}\"/>", c.index);
                }
            }
            group(
                &mut out,
                "control-normals",
                format!(
                    r#"{round} stroke="{}" stroke-width="{}""#,
                    style::hex(style::NORMAL),
                    num(style::NORMAL_WIDTH * s)
                ),
                body,
            );
        }
        if layers.control_polygon {
            let mut body = String::new();
            let r = num(style::POINT_RADIUS * s);
            for c in &self.curves {
                for q in &c.control {
                    let p = self.frame.pixel_from_canvas(q.p);
                    if p.is_finite() {
                        let _ = writeln!(
                            body,
                            "<circle cx=\"{}\" cy=\"{}\" r=\"{r}\"/>",
                            num(p.x),
                            num(p.y)
                        );
                    }
                }
            }
            group(
                &mut out,
                "control-points",
                format!(
                    r#"fill="{}" stroke="{}" stroke-width="{}""#,
                    style::hex(style::POINT_FILL),
                    style::hex(style::CONTROL),
                    num(style::CONTROL_WIDTH * s)
                ),
                body,
            );
        }
        out.push_str("</svg>\n");
        out
    }
}
