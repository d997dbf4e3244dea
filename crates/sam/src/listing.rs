//! Long per-coordinate lists cut for a terminal: a model of 1000 coordinates would print
//! a line per coordinate in `sam check`, `sam run` and `sam compare` (over 2000 lines on
//! `examples/large_boom.toml`). A list of at most [`MAX_LISTED`] items is shown whole;
//! a longer one shows its first [`FIRST_LISTED`] items and the [`LARGEST_LISTED`] largest
//! of the others, in their order, each run of items left out standing as one line
//! "… K more" (a run of one is shown instead).
//!
//! ```
//! use sam::listing::{listed, Listed};
//! let sizes: Vec<f64> = (0..100).map(|i| if i == 50 { 9.0 } else { 0.0 }).collect();
//! let shown = listed(&sizes);
//! assert_eq!(shown[..4], [0, 1, 2, 3].map(Listed::Item));
//! assert_eq!(shown[4..], [Listed::Gap(46), Listed::Item(50), Listed::Gap(49)]);
//! // A short list is shown whole.
//! assert_eq!(listed(&[1.0, 2.0]), [Listed::Item(0), Listed::Item(1)]);
//! ```

/// Lists of at most this many items are shown whole.
pub const MAX_LISTED: usize = 16;
/// A longer list shows its first this many items...
pub const FIRST_LISTED: usize = 4;
/// ... and the this many largest of the others (those of size 0 are not shown).
pub const LARGEST_LISTED: usize = 8;

/// One line of a cut list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Listed {
    /// The item of this index is shown.
    Item(usize),
    /// This many items in a row are left out.
    Gap(usize),
}

/// The lines of a list of items of `sizes` (one per item, e.g. max |q_r|; a NaN counts as
/// the largest, so it is shown): all items if there are at most [`MAX_LISTED`],
/// otherwise the first [`FIRST_LISTED`] and the [`LARGEST_LISTED`] largest nonzero others,
/// with the gaps between them.
pub fn listed(sizes: &[f64]) -> Vec<Listed> {
    let n = sizes.len();
    if n <= MAX_LISTED {
        return (0..n).map(Listed::Item).collect();
    }
    let mut rest: Vec<usize> = (FIRST_LISTED..n).filter(|&i| sizes[i] != 0.0).collect();
    // Largest first (NaN above every number), the lower index first among equals.
    let key = |i: usize| {
        if sizes[i].is_nan() {
            f64::INFINITY
        } else {
            sizes[i].abs()
        }
    };
    rest.sort_by(|&a, &b| key(b).total_cmp(&key(a)).then(a.cmp(&b)));
    rest.truncate(LARGEST_LISTED);
    rest.sort_unstable();
    let mut out = Vec::new();
    let mut next = 0;
    // A gap of one item is shown instead: its line costs no more than the gap's.
    let gap = |out: &mut Vec<Listed>, from: usize, to: usize| match to - from {
        0 => {}
        1 => out.push(Listed::Item(from)),
        k => out.push(Listed::Gap(k)),
    };
    for i in (0..FIRST_LISTED).chain(rest) {
        gap(&mut out, next, i);
        out.push(Listed::Item(i));
        next = i + 1;
    }
    gap(&mut out, next, n);
    out
}

/// The line standing for `k` items left out, indented by `indent` spaces:
/// "… 12 more coordinates" and `why` after it (e.g. ", smaller; all in the table"),
/// which callers give on a list's first gap only.
pub fn gap_line(indent: usize, k: usize, why: &str) -> String {
    let what = if k == 1 { "coordinate" } else { "coordinates" };
    format!("{:indent$}… {k} more {what}{why}\n", "")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_and_the_largest_are_kept_in_order() {
        let mut sizes = vec![1.0; 1000];
        sizes[999] = 5.0;
        sizes[500] = f64::NAN;
        sizes[10] = -7.0;
        sizes[998] = 3.0;
        sizes[12] = 2.0;
        let shown = listed(&sizes);
        let items: Vec<usize> = shown
            .iter()
            .filter_map(|l| match l {
                Listed::Item(i) => Some(*i),
                Listed::Gap(_) => None,
            })
            .collect();
        // NaN, |-7|, 5, 3 and 2 are the largest, then three of the ties of 1.0, by the
        // lower index (4, 5, 6). The gap of one, 11, is shown; 7..9 is a gap.
        assert_eq!(items, [0, 1, 2, 3, 4, 5, 6, 10, 11, 12, 500, 998, 999]);
        assert_eq!(shown[7], Listed::Gap(3));
        let left_out: usize = shown
            .iter()
            .map(|l| match l {
                Listed::Gap(k) => *k,
                Listed::Item(_) => 0,
            })
            .sum();
        assert_eq!(left_out + items.len(), 1000);
        assert_eq!(listed(&[0.0; 16]).len(), 16);
        assert_eq!(
            listed(&[0.0; 17]),
            [0, 1, 2, 3]
                .map(Listed::Item)
                .into_iter()
                .chain([Listed::Gap(13)])
                .collect::<Vec<_>>()
        );
    }
}
