//! Fast non-dominated sorting, Deb's constrained domination and the crowding distance (Deb,
//! Pratap, Agarwal & Meyarivan 2002, *A fast and elitist multiobjective genetic algorithm:
//! NSGA-II*, IEEE Trans. Evol. Comput. 6(2), 182–197, Sections III-A, III-B and VI).
//!
//! * Constrained domination (`limbkit.nsga2.domination`): with cv the total violation
//!   Σ_k max(0, g_k) (0 for a feasible point), a ≺ b when cv_a < cv_b and either is
//!   infeasible (a feasible point beats every infeasible one; of two infeasible points the
//!   smaller violation wins); when both are feasible, when a is no worse in every objective and
//!   better in at least one.
//! * Non-dominated sort: the fronts of Deb's fast non-dominated sort (each point's count of
//!   dominators and list of dominated points, peeled front by front, O(M N²)), computed by the
//!   efficient non-dominated sort with sequential search (ENS-SS, Zhang et al. 2015) on the
//!   feasible points and by violation on the others; rank 0 is the first front. Deb's pairwise
//!   sort is kept in the tests as the oracle.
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
    ///
    /// The fronts are those of Deb's O(M N²) fast non-dominated sort under constrained
    /// domination, found faster: the feasible points by the efficient non-dominated sort with
    /// sequential search (ENS-SS; Zhang, Tian, Cheng & Jin 2015, IEEE Trans. Evol. Comput.
    /// 19(2)): in lexicographic order of their objectives (a point can only be dominated by one
    /// before it), each point joins the first front none of whose points dominates it (with
    /// two objectives the front's last point decides: its f_2 is the front's smallest); the
    /// infeasible points after them, one front per distinct violation in increasing order.
    /// Each front is then listed in increasing index order, so the result is the same as the
    /// pairwise sort's (tested).
    pub(crate) fn sort(&mut self, f: &[f64], m: usize, cv: &[f64], n: usize) {
        self.rank.clear();
        self.rank.resize(n, usize::MAX);
        self.n_fronts = 0;
        let mut order = std::mem::take(&mut self.order);
        order.clear();
        // As `constrained_dominates`: a violation that is not > 0 (0, or NaN) is feasible.
        order.extend((0..n).filter(|&i| cv[i] <= 0.0 || cv[i].is_nan()));
        let row = |i: usize| &f[i * m..(i + 1) * m];
        order.sort_by(|&a, &b| {
            row(a)
                .iter()
                .zip(row(b))
                .map(|(x, y)| x.total_cmp(y))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(a.cmp(&b))
        });
        for &p in &order {
            let fp = row(p);
            let mut k = 0;
            while k < self.n_fronts {
                let front = &self.fronts[k];
                let dominated = if m == 2 {
                    front
                        .last()
                        .is_some_and(|&q| constrained_dominates(row(q), 0.0, fp, 0.0))
                } else {
                    front
                        .iter()
                        .rev()
                        .any(|&q| constrained_dominates(row(q), 0.0, fp, 0.0))
                };
                if !dominated {
                    break;
                }
                k += 1;
            }
            if k == self.n_fronts {
                self.open_front();
            }
            self.fronts[k].push(p);
            self.rank[p] = k;
        }
        order.clear();
        order.extend((0..n).filter(|&i| cv[i] > 0.0));
        order.sort_by(|&a, &b| cv[a].total_cmp(&cv[b]).then(a.cmp(&b)));
        let mut last = None;
        for &p in &order {
            if last != Some(cv[p]) {
                self.open_front();
                last = Some(cv[p]);
            }
            let k = self.n_fronts - 1;
            self.fronts[k].push(p);
            self.rank[p] = k;
        }
        self.order = order;
        for front in &mut self.fronts[..self.n_fronts] {
            front.sort_unstable();
        }
        self.crowding.clear();
        self.crowding.resize(n, 0.0);
        for k in 0..self.n_fronts {
            let front = std::mem::take(&mut self.fronts[k]);
            self.crowd(&front, f, m);
            self.fronts[k] = front;
        }
    }

    /// Starts an empty front (reusing its buffer).
    fn open_front(&mut self) {
        if self.fronts.len() <= self.n_fronts {
            self.fronts.push(Vec::new());
        }
        self.fronts[self.n_fronts].clear();
        self.n_fronts += 1;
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

    /// Deb's fast non-dominated sort, pairwise (the oracle): the fronts, each in index order.
    fn pairwise_fronts(f: &[f64], m: usize, cv: &[f64], n: usize) -> Vec<Vec<usize>> {
        let row = |i: usize| &f[i * m..(i + 1) * m];
        let mut count = vec![0usize; n];
        let mut dominated = vec![Vec::new(); n];
        for p in 0..n {
            for q in 0..n {
                if constrained_dominates(row(p), cv[p], row(q), cv[q]) {
                    dominated[p].push(q);
                    count[q] += 1;
                }
            }
        }
        let mut fronts = Vec::new();
        let mut cur: Vec<usize> = (0..n).filter(|&p| count[p] == 0).collect();
        while !cur.is_empty() {
            let mut next = Vec::new();
            for &p in &cur {
                for &q in &dominated[p] {
                    count[q] -= 1;
                    if count[q] == 0 {
                        next.push(q);
                    }
                }
            }
            next.sort_unstable();
            fronts.push(cur);
            cur = next;
        }
        fronts
    }

    #[test]
    fn sequential_search_gives_the_pairwise_fronts() {
        use rand_chacha::ChaCha8Rng;
        use rand_chacha::rand_core::{Rng, SeedableRng};
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut s = Sorter::default();
        for trial in 0..300 {
            let m = 2 + trial % 3;
            let n = 1 + (rng.next_u32() % 60) as usize;
            // Coarse values (many ties and duplicates), a third of the points infeasible with
            // few distinct violations.
            let f: Vec<f64> = (0..n * m).map(|_| f64::from(rng.next_u32() % 7)).collect();
            let cv: Vec<f64> = (0..n)
                .map(|_| match rng.next_u32() % 6 {
                    0 => 0.5,
                    1 => f64::from(1 + rng.next_u32() % 3),
                    _ => 0.0,
                })
                .collect();
            s.sort(&f, m, &cv, n);
            let want = pairwise_fronts(&f, m, &cv, n);
            assert_eq!(&s.fronts[..s.n_fronts], &want[..], "trial {trial}");
            for (k, front) in want.iter().enumerate() {
                assert!(front.iter().all(|&p| s.rank[p] == k));
            }
        }
    }
}
