//! Quality indicators of an approximation of a Pareto front (all objectives minimised):
//! the exact hypervolume for two and three objectives, and the inverted generational distance.
//!
//! * Hypervolume (`limbkit.nsga2.hypervolume`; Zitzler & Thiele 1998): the Lebesgue measure of
//!   the region dominated by the points and bounded by the reference point r,
//!   HV = λ(∪_i [f_i, r]). Points that do not dominate r strictly in every objective add nothing
//!   and are skipped. Two objectives: points sorted by f_1, a staircase sweep,
//!   HV = Σ (r_1 − f_1,i)(f_2,prev − f_2,i) over the points that lower the staircase (exact,
//!   O(n log n)). Three objectives: points sorted by f_3; between consecutive f_3 levels the slab
//!   contributes its thickness times the 2-D hypervolume of the points below it (exact,
//!   O(n² log n), ample for the few hundred points of a front).
//! * IGD (`limbkit.nsga2.igd`; Coello & Reyes Sierra 2004): the mean, over the points z of a
//!   reference front Z, of the Euclidean distance from z to its nearest point of the
//!   approximation A: IGD(A, Z) = (1/|Z|) Σ_z min_a ‖a − z‖₂. Small when A is both close to and
//!   spread over the true front.
//!
//! Values are in the objectives' own units (HV in their product).

use super::error::OptimizeError;

fn check(points: &[Vec<f64>], m: usize) -> Result<(), OptimizeError> {
    for (i, p) in points.iter().enumerate() {
        if p.len() != m {
            return Err(OptimizeError::Problem {
                reason: format!("point {i} has {} objectives, expected {m}", p.len()),
            });
        }
        if p.iter().any(|v| !v.is_finite()) {
            return Err(OptimizeError::Problem {
                reason: format!("point {i} has a non-finite objective"),
            });
        }
    }
    Ok(())
}

/// The exact hypervolume of `points` (each of 2 or 3 objectives, minimised) with respect to
/// `reference` (`limbkit.nsga2.hypervolume`), in the product of the objectives' units.
///
/// # Errors
/// [`OptimizeError::Problem`] when the reference has other than 2 or 3 coordinates, is not
/// finite, or a point's length differs from it or holds a non-finite value.
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64]) -> Result<f64, OptimizeError> {
    let m = reference.len();
    if !(m == 2 || m == 3) || reference.iter().any(|v| !v.is_finite()) {
        return Err(OptimizeError::Problem {
            reason: format!(
                "the exact hypervolume needs a finite reference point of 2 or 3 objectives, got {m}"
            ),
        });
    }
    check(points, m)?;
    let inside: Vec<&[f64]> = points
        .iter()
        .filter(|p| p.iter().zip(reference).all(|(a, r)| a < r))
        .map(Vec::as_slice)
        .collect();
    if m == 2 {
        let mut pts: Vec<[f64; 2]> = inside.iter().map(|p| [p[0], p[1]]).collect();
        return Ok(hv2(&mut pts, reference[0], reference[1]));
    }
    let mut pts: Vec<[f64; 3]> = inside.iter().map(|p| [p[0], p[1], p[2]]).collect();
    pts.sort_by(|a, b| a[2].total_cmp(&b[2]));
    let mut slab: Vec<[f64; 2]> = Vec::with_capacity(pts.len());
    let mut hv = 0.0;
    for (i, p) in pts.iter().enumerate() {
        slab.push([p[0], p[1]]);
        let next = pts.get(i + 1).map_or(reference[2], |q| q[2]);
        let dz = next - p[2];
        if dz > 0.0 {
            let mut s = slab.clone();
            hv += dz * hv2(&mut s, reference[0], reference[1]);
        }
    }
    Ok(hv)
}

/// 2-D staircase sweep; `pts` strictly inside the reference box, reordered.
fn hv2(pts: &mut [[f64; 2]], r1: f64, r2: f64) -> f64 {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut hv = 0.0;
    let mut level = r2;
    for p in pts.iter() {
        if p[1] < level {
            hv += (r1 - p[0]) * (level - p[1]);
            level = p[1];
        }
    }
    hv
}

/// The inverted generational distance of `approximation` to `reference_front`
/// (`limbkit.nsga2.igd`): the mean Euclidean distance from each reference point to its nearest
/// approximation point, in the objectives' units.
///
/// # Errors
/// [`OptimizeError::Problem`] when either set is empty, the points differ in length, or a value
/// is not finite.
pub fn igd(approximation: &[Vec<f64>], reference_front: &[Vec<f64>]) -> Result<f64, OptimizeError> {
    let (Some(a0), false) = (approximation.first(), reference_front.is_empty()) else {
        return Err(OptimizeError::Problem {
            reason: "IGD needs a non-empty approximation and reference front".into(),
        });
    };
    let m = a0.len();
    check(approximation, m)?;
    check(reference_front, m)?;
    let total: f64 = reference_front
        .iter()
        .map(|z| {
            approximation
                .iter()
                .map(|a| a.iter().zip(z).map(|(x, y)| (x - y) * (x - y)).sum::<f64>())
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        })
        .sum();
    Ok(total / reference_front.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_objective_hypervolume_by_hand() {
        // Points (1,3), (2,2), (3,1), reference (4,4): staircase of areas
        // (4−1)(4−3) + (4−2)(3−2) + (4−3)(2−1) = 3 + 2 + 1 = 6.
        let p = vec![vec![2.0, 2.0], vec![1.0, 3.0], vec![3.0, 1.0]];
        assert_eq!(hypervolume(&p, &[4.0, 4.0]).unwrap(), 6.0);
        // A dominated point and one outside the box change nothing.
        let mut q = p.clone();
        q.push(vec![3.0, 3.0]);
        q.push(vec![0.5, 4.0]);
        assert_eq!(hypervolume(&q, &[4.0, 4.0]).unwrap(), 6.0);
        assert_eq!(hypervolume(&[], &[4.0, 4.0]).unwrap(), 0.0);
    }

    #[test]
    fn three_objective_hypervolume_by_hand() {
        // One point (1,1,1) with reference (2,3,4): a box of 1·2·3 = 6.
        assert_eq!(
            hypervolume(&[vec![1.0, 1.0, 1.0]], &[2.0, 3.0, 4.0]).unwrap(),
            6.0
        );
        // Two boxes [0,2]×[0,1]×[0,1] ∪ [0,1]×[0,2]×[0,1] from (0,1,0) and (1,0,0) with
        // reference (2,2,1), plus (0,0,0.5) adding [0,2]×[0,2]×[0.5,1] minus the overlap:
        // union = 3 (the two boxes: 2 + 2 − 1) … in z ∈ [0,0.5): 3 × 0.5 = 1.5 (area of the
        // L-shape 2·2 − 1·1 = 3); z ∈ [0.5,1): the full square 4 × 0.5 = 2. Total 3.5.
        let p = vec![
            vec![0.0, 1.0, 0.0],
            vec![1.0, 0.0, 0.0],
            vec![0.0, 0.0, 0.5],
        ];
        assert_eq!(hypervolume(&p, &[2.0, 2.0, 1.0]).unwrap(), 3.5);
        assert!(hypervolume(&p, &[1.0; 4]).is_err());
        assert!(hypervolume(&[vec![f64::NAN, 0.0]], &[1.0, 1.0]).is_err());
    }

    #[test]
    fn igd_by_hand() {
        // Reference (0,1), (1,0); approximation (0,1): distances 0 and √2, mean √2/2.
        let z = vec![vec![0.0, 1.0], vec![1.0, 0.0]];
        let v = igd(&[vec![0.0, 1.0]], &z).unwrap();
        assert!((v - std::f64::consts::SQRT_2 / 2.0).abs() < 1e-15);
        assert_eq!(igd(&z, &z).unwrap(), 0.0);
        assert!(igd(&[], &z).is_err());
    }
}
