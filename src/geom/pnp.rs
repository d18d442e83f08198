//! The point-normal pair.

use glam::DVec2;

use super::GeomError;

/// A point-normal pair (PNP) `P = (p, n)`: a point `p` and a unit normal `n`.
///
/// The fields are public for convenient reading. Every function of
/// [`crate::geom`] assumes `|n| = 1`; build pairs with [`Pnp::new`], which
/// normalises and validates, unless the normal is known to be unit already.
///
/// ```
/// use pnp_sketch::geom::{DVec2, Pnp};
/// let a = Pnp::new(DVec2::new(1.0, 2.0), DVec2::new(0.0, 3.0))?;
/// assert_eq!(a.n, DVec2::Y);
/// assert!(Pnp::new(DVec2::ZERO, DVec2::ZERO).is_err());
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// In memory a pair is its four numbers `p.x, p.y, n.x, n.y` (`repr(C)`,
/// [`bytemuck::Pod`]), which the kernels write as whole vectors.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    serde::Serialize,
    serde::Deserialize,
    bytemuck::Pod,
    bytemuck::Zeroable,
)]
#[repr(C)]
pub struct Pnp {
    /// The point's position, in the caller's coordinate space.
    pub p: DVec2,
    /// The unit normal at the point.
    pub n: DVec2,
}

impl Pnp {
    /// A pair with point `p` and normal `n / |n|`.
    ///
    /// # Errors
    /// [`GeomError::NonFinite`] if a coordinate is NaN or infinite, and
    /// [`GeomError::ZeroNormal`] if `n` is zero (or so tiny that it cannot be
    /// normalised in `f64`). Both carry `index: 0`.
    pub fn new(p: DVec2, n: DVec2) -> Result<Self, GeomError> {
        if !p.is_finite() || !n.is_finite() {
            return Err(GeomError::NonFinite { index: 0 });
        }
        // Scale by the largest component first, so that subnormal normals
        // still normalise instead of overflowing `1/|n|`.
        let scale = n.abs().max_element();
        if scale == 0.0 {
            return Err(GeomError::ZeroNormal { index: 0 });
        }
        let n = (n / scale).normalize();
        Ok(Self { p, n })
    }

    /// The same pair with its normal flipped: `(p, −n)`.
    ///
    /// Flipping both normals of an average leaves its point unchanged.
    #[must_use]
    pub fn flipped(self) -> Self {
        Self {
            p: self.p,
            n: -self.n,
        }
    }

    /// Whether both the point and the normal are finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.p.is_finite() && self.n.is_finite()
    }
}

/// Validates and normalises a whole slice, naming the first bad index.
pub(crate) fn validated(pnps: &[Pnp]) -> Result<Vec<Pnp>, GeomError> {
    pnps.iter()
        .enumerate()
        .map(|(index, q)| {
            Pnp::new(q.p, q.n).map_err(|e| match e {
                GeomError::NonFinite { .. } => GeomError::NonFinite { index },
                _ => GeomError::ZeroNormal { index },
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_normalises_and_rejects_bad_input() {
        let a = Pnp::new(DVec2::new(1.0, -1.0), DVec2::new(3.0, 4.0)).unwrap();
        assert!((a.n - DVec2::new(0.6, 0.8)).length() < 1e-15);
        assert_eq!(
            Pnp::new(DVec2::new(f64::NAN, 0.0), DVec2::X),
            Err(GeomError::NonFinite { index: 0 })
        );
        assert_eq!(
            Pnp::new(DVec2::ZERO, DVec2::new(0.0, f64::INFINITY)),
            Err(GeomError::NonFinite { index: 0 })
        );
        assert_eq!(
            Pnp::new(DVec2::ZERO, DVec2::ZERO),
            Err(GeomError::ZeroNormal { index: 0 })
        );
        // A subnormal normal still has a direction.
        let tiny = Pnp::new(DVec2::ZERO, DVec2::new(0.0, 1e-310)).unwrap();
        assert_eq!(tiny.n, DVec2::Y);
    }

    #[test]
    fn validated_names_the_index() {
        let ok = Pnp::new(DVec2::ZERO, DVec2::X).unwrap();
        let bad = Pnp {
            p: DVec2::ZERO,
            n: DVec2::ZERO,
        };
        assert_eq!(
            validated(&[ok, ok, bad]),
            Err(GeomError::ZeroNormal { index: 2 })
        );
    }
}
