//! Branch switches of the interface laws within one Newton solve: the evidence that the
//! non-smooth parts of the cohesive law (loading/unloading, open/closed, stick/slip) settle
//! instead of chattering (issue #4, item 3).
//!
//! At every Newton iterate each interface point is on one branch of its law, coded by
//! [`code`]: the loading state (elastic or unloading, softening, fully broken), whether its
//! damaged part is in contact, and whether its friction slides. A **switch** is a point whose
//! branch differs from the one it had at the previous iterate; a **reversal** is a switch back
//! onto a branch the point already held earlier in the same solve (A → B → A): the signature of
//! chatter, which a converging solve has few of and a stalling one piles up.

/// Loading state: 0 elastic or unloading, 1 softening, 2 fully broken (the two low bits).
pub const LOADING: u8 = 0b0011;
/// The damaged part of the point is in contact (normal jump below zero).
pub const CLOSED: u8 = 0b0100;
/// The point's friction slides (the return map is at the Coulomb limit).
pub const SLIDING: u8 = 0b1000;

/// Branch code of one point: `loading` (0, 1, 2) and the contact and slide flags.
pub fn code(loading: u8, closed: bool, sliding: bool) -> u8 {
    (loading & LOADING) | if closed { CLOSED } else { 0 } | if sliding { SLIDING } else { 0 }
}

/// The branch a code stands for (debug output): `elastic/unloading`, `softening closed sliding`, ….
pub fn describe(c: u8) -> String {
    let mut s =
        ["elastic/unloading", "softening", "broken"][(c & LOADING).min(2) as usize].to_string();
    if c & CLOSED != 0 {
        s.push_str(" closed");
    }
    if c & SLIDING != 0 {
        s.push_str(" sliding");
    }
    s
}

/// Which value of each kind a code holds, as a bit of the per-point `seen` mask: loading
/// values 0–2 in bits 0–2, contact (open, closed) in bits 3–4, slide (stick, slide) in bits 5–6.
fn kind_bits(c: u8) -> [u8; 3] {
    [
        1 << (c & LOADING).min(2),
        if c & CLOSED != 0 { 1 << 4 } else { 1 << 3 },
        if c & SLIDING != 0 { 1 << 6 } else { 1 << 5 },
    ]
}

/// Counts of one Newton solve (or, merged, of a step).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BranchStats {
    /// Point switches (a point whose code changed) summed over the iterations.
    pub switches: usize,
    /// Switches back onto a branch the point held earlier in the solve, in any kind.
    pub reversals: usize,
    /// Most switches of a single point.
    pub max_point_switches: usize,
    /// `[switches, reversals]` by kind: loading/unloading, open/closed, stick/slip.
    pub by_kind: [[usize; 2]; 3],
}

impl BranchStats {
    /// The counts of two solves of one step (a step repeated after on-demand insertion).
    pub fn merged(self, o: BranchStats) -> BranchStats {
        let mut by_kind = self.by_kind;
        for (a, b) in by_kind.iter_mut().zip(o.by_kind) {
            a[0] += b[0];
            a[1] += b[1];
        }
        BranchStats {
            switches: self.switches + o.switches,
            reversals: self.reversals + o.reversals,
            max_point_switches: self.max_point_switches.max(o.max_point_switches),
            by_kind,
        }
    }
}

/// Follows the branch codes of the interface points over the iterates of one solve.
#[derive(Clone, Debug, Default)]
pub struct BranchTracker {
    prev: Vec<u8>,
    /// The values of each kind the point held at an iterate of this solve ([`kind_bits`]).
    seen: Vec<u8>,
    count: Vec<u16>,
    stats: BranchStats,
}

impl BranchTracker {
    /// Starts a solve at the codes of its first iterate.
    pub fn start(&mut self, pattern: &[u8]) {
        self.prev.clear();
        self.prev.extend_from_slice(pattern);
        self.seen.clear();
        self.seen.extend(
            pattern
                .iter()
                .map(|&c| kind_bits(c).iter().fold(0, |a, b| a | b)),
        );
        self.count.clear();
        self.count.resize(pattern.len(), 0);
        self.stats = BranchStats::default();
    }

    /// Records the codes of the next iterate. A pattern of another length (the interfaces were
    /// renumbered) starts over, keeping the counts.
    pub fn observe(&mut self, pattern: &[u8]) {
        if pattern.len() != self.prev.len() {
            let stats = self.stats;
            self.start(pattern);
            self.stats = stats;
            return;
        }
        for (i, &c) in pattern.iter().enumerate() {
            if c == self.prev[i] {
                continue;
            }
            let (now, before) = (kind_bits(c), kind_bits(self.prev[i]));
            let mut reversed = false;
            for k in 0..3 {
                if now[k] != before[k] {
                    self.stats.by_kind[k][0] += 1;
                    if self.seen[i] & now[k] != 0 {
                        self.stats.by_kind[k][1] += 1;
                        reversed = true;
                    }
                    self.seen[i] |= now[k];
                }
            }
            if reversed {
                self.stats.reversals += 1;
            }
            self.count[i] = self.count[i].saturating_add(1);
            self.stats.switches += 1;
            self.stats.max_point_switches =
                self.stats.max_point_switches.max(self.count[i] as usize);
            self.prev[i] = c;
        }
    }

    /// The counts since [`BranchTracker::start`].
    pub fn stats(&self) -> BranchStats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switches_and_reversals_are_counted_per_point() {
        let mut t = BranchTracker::default();
        let el = code(0, false, false);
        let soft = code(1, false, false);
        let slide = code(1, true, true);
        t.start(&[el, el, soft]);
        // point 0 starts softening, point 2 closes and starts to slide
        t.observe(&[soft, el, slide]);
        let st = t.stats();
        assert_eq!(
            (st.switches, st.reversals, st.max_point_switches),
            (2, 0, 1)
        );
        // point 2's loading did not change (softening before and after)
        assert_eq!(st.by_kind, [[1, 0], [1, 0], [1, 0]]);
        // point 0 goes back to elastic: a reversal; point 2 stays
        t.observe(&[el, el, slide]);
        assert_eq!(t.stats().reversals, 1);
        // and forth again: a second reversal of the same point
        t.observe(&[soft, el, slide]);
        let st = t.stats();
        assert_eq!(
            (st.switches, st.reversals, st.max_point_switches),
            (4, 2, 3)
        );
        // a new branch is a switch, not a reversal
        t.observe(&[code(2, false, false), el, slide]);
        let st = t.stats();
        assert_eq!(
            (st.switches, st.reversals, st.max_point_switches),
            (5, 2, 4)
        );
        // point 2 opens and sticks again: back on its first contact and slide branches
        t.observe(&[code(2, false, false), el, soft]);
        let st = t.stats();
        assert_eq!((st.switches, st.reversals), (6, 3));
        assert_eq!(st.by_kind, [[4, 2], [2, 1], [2, 1]]);
        // a new solve starts from zero
        t.start(&[el]);
        assert_eq!(t.stats(), BranchStats::default());
    }

    #[test]
    fn renumbered_points_keep_the_counts() {
        let mut t = BranchTracker::default();
        t.start(&[0, 0]);
        t.observe(&[1, 0]);
        t.observe(&[1, 0, 0]);
        assert_eq!(t.stats().switches, 1);
        t.observe(&[1, 0, 1]);
        assert_eq!(t.stats().switches, 2);
        let a = BranchStats {
            switches: 2,
            reversals: 1,
            max_point_switches: 2,
            by_kind: [[2, 1], [0, 0], [0, 0]],
        };
        let b = BranchStats {
            switches: 3,
            reversals: 0,
            max_point_switches: 1,
            by_kind: [[1, 0], [2, 0], [1, 0]],
        };
        let m = a.merged(b);
        assert_eq!((m.switches, m.reversals, m.max_point_switches), (5, 1, 2));
        assert_eq!(m.by_kind, [[3, 1], [2, 0], [1, 0]]);
    }

    #[test]
    fn codes_are_distinct() {
        let mut all: Vec<u8> = (0..3)
            .flat_map(|l| [(false, false), (true, false), (true, true)].map(|(c, s)| code(l, c, s)))
            .collect();
        let n = all.len();
        all.sort_unstable();
        all.dedup();
        assert_eq!(all.len(), n);
        assert!(all.iter().all(|&c| c < 16));
        let mut names: Vec<String> = all.iter().map(|&c| describe(c)).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), n, "{names:?}");
        assert_eq!(describe(code(1, true, true)), "softening closed sliding");
    }
}
