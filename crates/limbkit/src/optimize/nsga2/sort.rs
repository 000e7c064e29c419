//! Fast non-dominated sorting, Deb's constrained domination and the crowding distance (Deb,
//! Pratap, Agarwal & Meyarivan 2002, *A fast and elitist multiobjective genetic algorithm:
//! NSGA-II*, IEEE Trans. Evol. Comput. 6(2), 182–197, Sections III-A, III-B and VI).
//!
//! * Constrained domination (`limbkit.nsga2.domination`): with cv the total violation
//!   Σ_k max(0, g_k) (0 for a feasible point), a ≺ b when cv_a < cv_b and either is
//!   infeasible (a feasible point beats every infeasible one; of two infeasible points the
//!   smaller violation wins); when both are feasible, when a is no worse in every objective and
//!   better in at least one.
//! * Fast non-dominated sort: each point's count of dominators and list of dominated points,
//!   peeled front by front (O(M N²)); rank 0 is the first front.
//! * Crowding distance (`limbkit.nsga2.crowding`): within one front, for each objective j with
//!   the front sorted by f_j, the boundary points get +∞ and an interior point i adds
//!   (f_j(next) − f_j(prev)) / (f_j,max − f_j,min) (nothing when the range is 0). Exact
//!   duplicates of an objective vector keep the distance only at their lowest index (0 for the
//!   others), which plays the part of pymoo's duplicate elimination in discrete spaces.

/// `true` when point `a` dominates point `b` under Deb's constrained domination
/// (`limbkit.nsga2.domination`); `cv_*` are total violations, 0 for feasible points.
#[inline]
pub fn constrained_dominates(fa: &[f64], cv_a: f64, fb: &[f64], cv_b: f64) -> bool {
    if cv_a > 0.0 || cv_b > 0.0 {
        return cv_a < cv_b;
    }
    let mut better = false;
    for (a, b) in fa.iter().zip(fb) {
        if a > b {
            return false;
        }
        if a < b {
            better = true;
        }
    }
    better
}

/// Indices of the non-dominated points of `points` (all objectives minimised, no
/// constraints), in input order; equal points are all kept.
pub fn non_dominated(points: &[Vec<f64>]) -> Vec<usize> {
    (0..points.len())
        .filter(|&i| {
            !points
                .iter()
                .any(|q| constrained_dominates(q, 0.0, &points[i], 0.0))
        })
        .collect()
}

/// Reusable buffers of the sort (no allocation once warmed up).
#[derive(Debug, Default)]
pub(crate) struct Sorter {
    dominated: Vec<Vec<usize>>,
    count: Vec<usize>,
    /// Rank of each point (0 = first front).
    pub rank: Vec<usize>,
    /// The fronts, each in increasing index order; only the first `n_fronts` are valid.
    pub fronts: Vec<Vec<usize>>,
    /// Number of valid fronts.
    pub n_fronts: usize,
    /// Crowding distance of each point within its front.
    pub crowding: Vec<f64>,
    order: Vec<usize>,
}

impl Sorter {
    /// Sorts the `n` points with objectives `f` (n × m, row-major) and violations `cv`.
    pub(crate) fn sort(&mut self, f: &[f64], m: usize, cv: &[f64], n: usize) {
        self.dominated
            .resize_with(n.max(self.dominated.len()), Vec::new);
        self.count.clear();
        self.count.resize(n, 0);
        self.rank.clear();
        self.rank.resize(n, usize::MAX);
        for d in &mut self.dominated[..n] {
            d.clear();
        }
        for p in 0..n {
            let fp = &f[p * m..(p + 1) * m];
            for q in (p + 1)..n {
                let fq = &f[q * m..(q + 1) * m];
                if constrained_dominates(fp, cv[p], fq, cv[q]) {
                    self.dominated[p].push(q);
                    self.count[q] += 1;
                } else if constrained_dominates(fq, cv[q], fp, cv[p]) {
                    self.dominated[q].push(p);
                    self.count[p] += 1;
                }
            }
        }
        self.n_fronts = 0;
        let next = |s: &mut Self| {
            if s.fronts.len() <= s.n_fronts {
                s.fronts.push(Vec::new());
            }
            s.fronts[s.n_fronts].clear();
            s.n_fronts += 1;
        };
        next(self);
        for p in 0..n {
            if self.count[p] == 0 {
                self.rank[p] = 0;
                self.fronts[0].push(p);
            }
        }
        loop {
            let k = self.n_fronts - 1;
            if self.fronts[k].is_empty() {
                self.n_fronts -= 1;
                break;
            }
            next(self);
            let (done, rest) = self.fronts.split_at_mut(k + 1);
            let nxt = &mut rest[0];
            for &p in &done[k] {
                for &q in &self.dominated[p] {
                    self.count[q] -= 1;
                    if self.count[q] == 0 {
                        self.rank[q] = k + 1;
                        nxt.push(q);
                    }
                }
            }
            nxt.sort_unstable();
        }
        self.crowding.clear();
        self.crowding.resize(n, 0.0);
        for k in 0..self.n_fronts {
            let front = std::mem::take(&mut self.fronts[k]);
            self.crowd(&front, f, m);
            self.fronts[k] = front;
        }
    }

    /// Crowding distances of one front into `self.crowding` (`limbkit.nsga2.crowding`).
    fn crowd(&mut self, front: &[usize], f: &[f64], m: usize) {
        let len = front.len();
        for &i in front {
            self.crowding[i] = 0.0;
        }
        if len <= 2 {
            for &i in front {
                self.crowding[i] = f64::INFINITY;
            }
            return;
        }
        for j in 0..m {
            self.order.clear();
            self.order.extend_from_slice(front);
            // Stable sort by the objective, ties by index: deterministic.
            self.order
                .sort_by(|&a, &b| f[a * m + j].total_cmp(&f[b * m + j]).then(a.cmp(&b)));
            let (lo, hi) = (f[self.order[0] * m + j], f[self.order[len - 1] * m + j]);
            self.crowding[self.order[0]] = f64::INFINITY;
            self.crowding[self.order[len - 1]] = f64::INFINITY;
            let range = hi - lo;
            if !(range > 0.0 && range.is_finite()) {
                continue;
            }
            for w in 1..len - 1 {
                let i = self.order[w];
                let d = (f[self.order[w + 1] * m + j] - f[self.order[w - 1] * m + j]) / range;
                self.crowding[i] += d;
            }
        }
        // Exact duplicates of an objective vector (common in discrete spaces) add no spread:
        // all but the lowest index get distance 0, so truncation drops them first.
        self.order.clear();
        self.order.extend_from_slice(front);
        self.order.sort_by(|&a, &b| {
            let (fa, fb) = (&f[a * m..(a + 1) * m], &f[b * m..(b + 1) * m]);
            fa.iter()
                .zip(fb)
                .map(|(x, y)| x.total_cmp(y))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(a.cmp(&b))
        });
        for w in 1..len {
            let (a, b) = (self.order[w - 1], self.order[w]);
            if f[a * m..(a + 1) * m] == f[b * m..(b + 1) * m] {
                self.crowding[b] = 0.0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fronts_and_crowding_by_hand() {
        // (1,4) (2,2) (4,1) are front 0; (3,3) is dominated by (2,2); (5,5) by all.
        let f = [1.0, 4.0, 3.0, 3.0, 2.0, 2.0, 5.0, 5.0, 4.0, 1.0];
        let cv = [0.0; 5];
        let mut s = Sorter::default();
        s.sort(&f, 2, &cv, 5);
        assert_eq!(s.n_fronts, 3);
        assert_eq!(s.fronts[0], vec![0, 2, 4]);
        assert_eq!(s.fronts[1], vec![1]);
        assert_eq!(s.fronts[2], vec![3]);
        // (2,2) is interior on both axes: (4−1)/3 + (4−1)/3 = 2.
        assert_eq!(s.crowding[2], 2.0);
        assert!(s.crowding[0].is_infinite() && s.crowding[4].is_infinite());
    }

    #[test]
    fn feasible_beats_infeasible_and_smaller_violation_wins() {
        assert!(constrained_dominates(&[9.0, 9.0], 0.0, &[0.0, 0.0], 0.1));
        assert!(constrained_dominates(&[9.0, 9.0], 0.1, &[0.0, 0.0], 0.2));
        assert!(!constrained_dominates(&[0.0, 0.0], 0.2, &[0.0, 0.0], 0.2));
        assert!(!constrained_dominates(&[1.0, 2.0], 0.0, &[2.0, 1.0], 0.0));
        assert!(!constrained_dominates(&[1.0, 1.0], 0.0, &[1.0, 1.0], 0.0));
        assert_eq!(
            non_dominated(&[
                vec![1.0, 1.0],
                vec![1.0, 1.0],
                vec![2.0, 0.5],
                vec![2.0, 2.0]
            ]),
            vec![0, 1, 2]
        );
    }
}
