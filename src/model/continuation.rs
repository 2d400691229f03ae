//! Path continuation: the one routine that follows a solution along a path
//! parameter s from s₀ to 1, with one set of step rules. The inverse
//! position's branches (9×9 loop system, [`inverse`](super::inverse)), the
//! fast path's tilt problem ([`fast`](super::fast)) and the fold table
//! ([`fold`](super::fold)) all
//! continue through it; what counts as "the same sheet" is the caller's
//! test inside `advance`, with [`MAX_TILT_JUMP`] as its common bound.

/// First step, as a fraction of the path from s₀ to 1.
const FIRST_STEP: f64 = 1.0 / 8.0;
/// Largest step, as a fraction of the path.
const MAX_STEP: f64 = 1.0 / 4.0;
/// Step growth after an accepted step.
const GROWTH: f64 = 1.5;
/// Smallest step, as a fraction of the path: the resolution with which the
/// continuation locates where a branch ends.
pub(crate) const MIN_STEP: f64 = 1e-4;

/// Largest change of a tilt angle α or β (rad) that one accepted step may
/// make: a larger jump means Newton left the sheet it started on.
pub(crate) const MAX_TILT_JUMP: f64 = 0.3;

/// Follows a solution from `start` (at s = `s0`) to s = 1. `advance(s, x)`
/// solves at `s` from the solution `x` at a smaller s and returns the new
/// solution if it lies on the same sheet. A rejected step is halved; the
/// continuation ends when the step falls below [`MIN_STEP`] of the path.
///
/// # Errors
/// `Err(s)`: the last s reached, where the branch ends (a fold) or
/// `advance` stopped converging.
pub(crate) fn follow<X: Copy>(start: X, s0: f64, mut advance: impl FnMut(f64, &X) -> Option<X>) -> Result<X, f64> {
    let span = 1.0 - s0;
    let (mut x, mut s, mut ds) = (start, s0, FIRST_STEP * span);
    while s < 1.0 {
        let next = (s + ds).min(1.0);
        match advance(next, &x) {
            Some(y) => {
                x = y;
                s = next;
                ds = (ds * GROWTH).min(MAX_STEP * span);
            }
            None if ds > MIN_STEP * span => ds *= 0.5,
            None => return Err(s),
        }
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reaches_the_end_of_a_regular_path() {
        // x(s) = s², solved exactly at every s.
        assert_eq!(follow(0.0, 0.0, |s, _| Some(s * s)), Ok(1.0));
    }

    #[test]
    fn locates_where_a_branch_ends_to_its_resolution() {
        // The sheet ends at s = 0.637: the continuation stops within
        // MIN_STEP before it, never beyond.
        let end = 0.637;
        let r = follow(0.0, 0.0, |s, _| (s <= end).then_some(s));
        let at = r.unwrap_err();
        assert!(at <= end && end - at <= MIN_STEP, "stopped at {at}");
        // From s0 = 0.5 the resolution is relative to the rest of the path.
        let at = follow(0.5, 0.5, |s, _| (s <= end).then_some(s)).unwrap_err();
        assert!(at <= end && end - at <= MIN_STEP * 0.5, "stopped at {at}");
    }
}
