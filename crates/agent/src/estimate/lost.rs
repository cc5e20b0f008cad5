//! The lost-command hypothesis: the filter's pose with a second filter beside it while a large
//! change of command may not have arrived.
//!
//! Over UDP a command can be lost, or arrive a cycle late and then be overwritten by the next
//! one (`physics.md` §2: "if no action arrives, the previous motor inputs go on being used";
//! §3.1: a clamped input stays in force until a new command arrives). For that cycle the motors
//! keep the previous input, and through the motor filter (§3.2, o' = ½u + ½o) the whole change
//! of command is lost once: a turn in place started or stopped a cycle late is out by
//! |Δu_r − Δu_l| radians (0.3, 17°), a straight by (Δu_r + Δu_l)/2 units (0.15). The filter's
//! command doubt (a Gaussian σ proportional to the change, [`super::FilterParams::command_doubt`])
//! cannot stand for such an all-or-nothing error, and once the pose is that far out the readings
//! that would correct it fail the gate.
//!
//! So when a command changes by at least [`FORK_CHANGE`] in rotation or translation, the cycle is
//! predicted twice: the main filter with the command sent, an alternative with the previous
//! input kept. Both take the same readings; each keeps its [score](PoseFilter::score) (the
//! log-likelihood of its innovations; an alternative starts from the main filter's, so the
//! difference counts the readings since the fork). Once the alternative is [`RESOLVE_CYCLES`]
//! old, or as soon as it leads by [`DECISIVE_SCORE`], it replaces the main filter when its
//! score exceeds the main's by the prior odds against a lost command, ln((1 − p)/p) with p =
//! [`super::FilterParams::command_loss`], and [`MODEL_DOUBT`] more; it is dropped when it trails
//! by [`DECISIVE_SCORE`], or after [`UNTOLD_CYCLES`]. Until then it is weighed on, through the
//! later changes of command (each forking an alternative of its own, up to [`MAX_ALTERNATIVES`]):
//! a loss along the heading is often not seen for tens of cycles, until a wall ahead is mapped
//! (the official C4 lab over a lossy link, fault seed 8 of the cli's `tests/lossy_link.rs`: a start
//! from 0.02 to 0.15 lost twice, a command dropped and the next one late, put the estimate 0.24
//! ahead in a corridor whose walls were still unknown; the scores stayed level for 50 cycles, and
//! with the alternative dropped after [`RESOLVE_CYCLES`] the map was then built from the wrong
//! pose and the robot collided 6 times). With every command arriving an alternative is a whole
//! cycle's change away from the readings and trails, or is never told apart and dropped.
//!
//! The hypotheses are compared on the same readings: every reading a filter has a prediction of
//! counts once in its score, fused or not (one left out as far farther than the walls, or fused
//! only after its doubt was admitted, [`PoseFilter::update_ir_or_doubt_position`]), and an IR
//! reading that some hypothesis has no prediction of counts for none of them
//! ([`PoseFilter::with_ir_term`]). Otherwise the hypothesis that predicts least gains: a pose
//! far off sees fewer of the known walls.
//!
//! Without a compass (C5) the heading has only the walls and the beacons: the prior is far lower
//! ([`BLIND_LOSSY_LINK`]) and so is each reading's weight in the score
//! ([`super::BLIND_SCORE_CAP`]).
use super::filter::PoseFilter;

/// The smallest change of command whose loss is worth a second hypothesis: in rotation
/// |Δu_r − Δu_l| (radians over the whole lag) or in translation |Δu_r + Δu_l|/2 (lab units).
pub const FORK_CHANGE: f64 = 0.1;
/// The prior of a lost command over a link that loses 5 % of the actions and delays 5 % (as
/// `serve --drop-actions 0.05 --late-actions 0.05`): one command in ten.
pub const LOSSY_LINK: f64 = 0.1;
/// The prior of a lost command without a compass (C5): one in a thousand, whatever the link.
/// The heading has only the walls and the beacons, and an alternative must lead by
/// ln 999 + [`MODEL_DOUBT`] ≈ 8.9. Measured 2026-12-24 on the official C5 lab over 300 lossy
/// links (`bench --challenge c5 --seeds 300 --drop-actions 0.05 --late-actions 0.05`): 290
/// successes, 24 runs with collisions (the filter alone: 259 and 78); at 0.01, 293 and 17, but
/// 38 of 3455 C5 runs without faults changed (26 slower) against 6.
pub const BLIND_LOSSY_LINK: f64 = 0.001;
/// Cycles of readings before an alternative may replace the main filter (sooner only by
/// [`DECISIVE_SCORE`]).
pub const RESOLVE_CYCLES: u32 = 6;
/// The most cycles an alternative the readings have not told apart from the main filter is
/// weighed: the C4 fault seed 8 (module documentation) collided 8 times with 50, not with 100
/// (nor 200).
pub const UNTOLD_CYCLES: u32 = 100;
/// The most alternatives weighed at once (the ones trailing most are dropped first). With 4, a
/// run's frequent changes of command (the approach to a stop, a start, a run backed out) could
/// push out the one alternative that was right before the readings told it: fault seed 47 of
/// `lossy_link.rs`, its estimate left 0.2 behind along a corridor and a collision at its dead
/// end; with 8, none of fault seeds 1–60 collides and of 61–140 one (84), as with 4.
pub const MAX_ALTERNATIVES: usize = 8;
/// A difference of scores that decides at once, either way: two readings at the score's cap
/// ([`PoseFilter::score`]).
pub const DECISIVE_SCORE: f64 = 8.0;
/// The lead the alternative needs beyond the prior odds: the readings' model is not exact (the
/// IR geometry, the roundings), and with five readings a cycle the wrong hypothesis leads by a
/// few units by chance. Measured at C4 without faults (50 generated labs × 3 seeds): with the
/// prior odds alone the alternative took over wrongly often enough to put the heading out by
/// more than 5° in 36 runs of 150 (up to 18.5°; 0 with the filter alone), with 2 more in 6 (up
/// to 13.2°); with 3 or 4 more, real losses went unweighed (`tests/lossy_link.rs` of the cli:
/// fault seed 4 collided twice, fault seed 2 eight times).
pub const MODEL_DOUBT: f64 = 2.0;

/// The main filter and, after large changes of command, the alternatives (module
/// documentation).
#[derive(Debug, Clone)]
pub struct Hypotheses {
    main: PoseFilter,
    alternatives: Vec<Alternative>,
    /// ln((1 − p)/p) + [`MODEL_DOUBT`]: how much better an alternative must explain the
    /// readings.
    prior_odds: f64,
}

/// The filter that assumes the command of cycle `age` cycles ago did not arrive.
#[derive(Debug, Clone)]
struct Alternative {
    filter: PoseFilter,
    age: u32,
}

impl Hypotheses {
    /// The main filter alone; `command_loss` the prior probability of a lost command (0: no
    /// alternative is ever weighed, the main filter is the filter alone).
    pub fn new(main: PoseFilter, command_loss: f64) -> Hypotheses {
        let p = command_loss.clamp(0.0, 0.5);
        Hypotheses {
            main,
            alternatives: Vec::new(),
            prior_odds: ((1.0 - p) / p).ln() + MODEL_DOUBT,
        }
    }

    /// The filter whose pose the agent drives by.
    pub fn main(&self) -> &PoseFilter {
        &self.main
    }

    /// Whether an alternative is being weighed.
    pub fn weighing(&self) -> bool {
        !self.alternatives.is_empty()
    }

    /// How far the alternative leads the main filter (module documentation).
    fn lead(&self, alternative: &Alternative) -> f64 {
        alternative.filter.score() - self.main.score()
    }

    /// One cycle of motion with the command `(u_r, u_l)` sent for it ([`PoseFilter::predict`]).
    /// `may_fork`: this is the first cycle the command may have been applied in (the first
    /// step since the last Measures), so its loss is an alternative's.
    pub fn predict(&mut self, u_r: f64, u_l: f64, collided: bool, may_fork: bool) {
        let (prev_r, prev_l) = self.main.last_command();
        let (dr, dl) = (u_r - prev_r, u_l - prev_l);
        let large = (dr - dl).abs() >= FORK_CHANGE || ((dr + dl) / 2.0).abs() >= FORK_CHANGE;
        let forked = (may_fork && large && self.prior_odds.is_finite()).then(|| {
            let mut filter = self.main.clone();
            filter.predict(prev_r, prev_l, collided);
            Alternative { filter, age: 0 }
        });
        self.main.predict(u_r, u_l, collided);
        for alternative in &mut self.alternatives {
            alternative.filter.predict(u_r, u_l, collided);
        }
        if let Some(forked) = forked {
            self.alternatives.push(forked);
            // The ones trailing most go first (a stable sort: the older first among equals).
            self.alternatives
                .sort_by(|a, b| b.filter.score().total_cmp(&a.filter.score()));
            self.alternatives.truncate(MAX_ALTERNATIVES);
        }
    }

    /// Applies one cycle's updates to every hypothesis; returns what `update` returned for the
    /// main filter.
    pub fn update<T>(&mut self, mut update: impl FnMut(&mut PoseFilter) -> T) -> T {
        for alternative in &mut self.alternatives {
            update(&mut alternative.filter);
        }
        update(&mut self.main)
    }

    /// The end of a cycle's updates: the alternatives age; one [`DECISIVE_SCORE`] behind the
    /// main filter or [`UNTOLD_CYCLES`] old is dropped, and the one leading most, once
    /// [`RESOLVE_CYCLES`] old or [`DECISIVE_SCORE`] ahead, replaces the main filter when its
    /// lead exceeds the prior odds (module documentation).
    pub fn end_cycle(&mut self) {
        self.compare_common_readings();
        let decisive = DECISIVE_SCORE.max(self.prior_odds);
        self.drop_trailing(decisive);
        for alternative in &mut self.alternatives {
            alternative.age += 1;
        }
        let mut best: Option<(usize, f64)> = None;
        for (i, alternative) in self.alternatives.iter().enumerate() {
            let lead = self.lead(alternative);
            let due = alternative.age >= RESOLVE_CYCLES || lead >= decisive;
            if due && lead > self.prior_odds && best.is_none_or(|(_, b)| lead > b) {
                best = Some((i, lead));
            }
        }
        if let Some((i, _)) = best {
            self.main = self.alternatives.remove(i).filter;
            self.drop_trailing(decisive);
        }
    }

    /// Leaves in every hypothesis's score only the IR readings of this cycle that all of them
    /// predicted ([`PoseFilter::with_ir_term`]). A reading one hypothesis has no prediction of
    /// (its pose in another cell, an unknown wall in the cone, the wall out of reach) would
    /// otherwise count against the others alone: on gen-c5-s10-032 at noise seed 1, with C4's
    /// weighing at C5, an alternative 23° and 0.4 off took over after 9 cycles by a lead of 9.8
    /// that was mostly readings it did not score.
    fn compare_common_readings(&mut self) {
        for sensor in 0..4 {
            let all = self.main.has_ir_term(sensor)
                && self
                    .alternatives
                    .iter()
                    .all(|alternative| alternative.filter.has_ir_term(sensor));
            if !all {
                self.main.forget_ir_term(sensor);
                for alternative in &mut self.alternatives {
                    alternative.filter.forget_ir_term(sensor);
                }
            }
        }
        self.main.keep_ir_terms();
        for alternative in &mut self.alternatives {
            alternative.filter.keep_ir_terms();
        }
    }

    /// Drops the alternatives `decisive` behind the main filter, or [`UNTOLD_CYCLES`] old.
    fn drop_trailing(&mut self, decisive: f64) {
        let main = self.main.score();
        self.alternatives.retain(|alternative| {
            alternative.filter.score() - main > -decisive && alternative.age < UNTOLD_CYCLES
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::estimate::FilterParams;
    use crate::ir_model::Pose;

    const START: Pose = Pose {
        x: 0.0,
        y: 0.0,
        theta: 0.0,
    };

    /// The filter's defaults with a command lost one time in ten.
    fn lossy() -> FilterParams {
        FilterParams {
            command_loss: 0.1,
            ..FilterParams::default()
        }
    }

    /// A turn in place left at full power from rest for three cycles, then a stop, over
    /// `cycles` cycles, the commands of the cycles in `lost` not arriving; the compass read
    /// noise-free (rounded to 1°). `weigh`: forks allowed. The largest heading error (degrees)
    /// from the third cycle on, but for the lost cycles themselves.
    fn turn(lost: &[usize], cycles: usize, weigh: bool) -> f64 {
        let params = lossy();
        let mut hypotheses = Hypotheses::new(
            PoseFilter::new(START, 0.01, 0.01, params.clone()),
            params.command_loss,
        );
        let mut truth = PoseFilter::new(START, 0.01, 0.01, params);
        let mut applied = (0.0, 0.0);
        let mut worst: f64 = 0.0;
        for k in 0..cycles {
            let sent = if k < 3 { (0.15, -0.15) } else { (0.0, 0.0) };
            if !lost.contains(&k) {
                applied = sent;
            }
            truth.predict(applied.0, applied.1, false);
            hypotheses.predict(sent.0, sent.1, false, weigh);
            let compass = truth.pose().theta.to_degrees().round();
            hypotheses.update(|f| f.update_compass(compass));
            hypotheses.end_cycle();
            if k >= 2 && !lost.contains(&k) {
                let error = truth.pose().theta - hypotheses.main().pose().theta;
                worst = worst.max(error.to_degrees().abs());
            }
        }
        worst
    }

    #[test]
    fn a_lost_command_at_the_start_or_the_end_of_a_turn_is_found_by_the_readings() {
        // The lost command's effect shows in the compass at the next cycle; from the one after
        // the estimate has it.
        for lost in [&[][..], &[0], &[3]] {
            let worst = turn(lost, 12, true);
            assert!(worst < 2.0, "lost {lost:?}: {worst:.1}°");
        }
        // Without the alternative, a stop lost leaves the heading far out: the compass is gated
        // out for cycles.
        let worst = turn(&[3], 12, false);
        assert!(worst > 10.0, "{worst:.1}°");
    }

    #[test]
    fn a_reading_only_one_hypothesis_predicts_does_not_decide_between_them() {
        use crate::ir_model::IrPrediction;
        // A wall 1 ahead of the left sensor, as the turned filter predicts it; the alternative
        // (the start of the turn lost, still facing East) predicts nothing there.
        let wall = IrPrediction {
            d: 1.0,
            grad: [0.0, 1.0, 0.0],
        };
        let run = |compass: bool| {
            let params = lossy();
            let mut hypotheses = Hypotheses::new(
                PoseFilter::new(START, 0.01, 0.01, params.clone()),
                params.command_loss,
            );
            hypotheses.predict(0.15, -0.15, false, true);
            assert!(hypotheses.weighing());
            for _ in 0..=RESOLVE_CYCLES {
                hypotheses.predict(0.0, 0.0, false, false);
                hypotheses.update(|filter| {
                    if filter.pose().theta > 0.1 {
                        // Far from the prediction: rejected, the cap.
                        filter.with_ir_term(1, |filter| filter.update_ir(5.0, &wall));
                    }
                    if compass {
                        filter.update_compass(0.0);
                    }
                });
                hypotheses.end_cycle();
            }
            hypotheses.main().pose().theta
        };
        // Counted against the filter that predicted it alone, the alternative would lead by
        // the cap each cycle and take over; compared on the readings both predict, nothing
        // tells them apart.
        let turned = run(false);
        assert!(turned > 0.2, "{turned}");
        // A reading both predict decides: the compass at the start's heading.
        let kept = run(true);
        assert!(kept.abs() < 0.05, "{kept}");
    }

    #[test]
    fn small_changes_of_command_are_not_doubted() {
        let params = lossy();
        let mut hypotheses = Hypotheses::new(
            PoseFilter::new(START, 0.01, 0.01, params.clone()),
            params.command_loss,
        );
        hypotheses.predict(0.05, 0.02, false, true);
        assert!(!hypotheses.weighing());
        hypotheses.predict(0.15, 0.15, false, false);
        assert!(
            !hypotheses.weighing(),
            "a later step of the same command: no fork"
        );
        hypotheses.predict(-0.15, 0.15, false, true);
        assert!(hypotheses.weighing());
        // No reading tells the two apart: the alternative is weighed on, and dropped only after
        // UNTOLD_CYCLES.
        for _ in 0..RESOLVE_CYCLES {
            hypotheses.end_cycle();
        }
        assert!(hypotheses.weighing(), "not told apart yet");
        for _ in RESOLVE_CYCLES..=UNTOLD_CYCLES {
            hypotheses.end_cycle();
        }
        assert!(!hypotheses.weighing());
        // Without a prior for a lost command, nothing is weighed.
        let params = FilterParams::default();
        let mut alone = Hypotheses::new(PoseFilter::new(START, 0.01, 0.01, params), 0.0);
        alone.predict(-0.15, 0.15, false, true);
        assert!(!alone.weighing());
    }

    #[test]
    fn a_lost_start_the_readings_see_only_thirty_cycles_later_is_still_found() {
        // A start from rest at full speed whose first command is lost: the robot is 0.075 behind
        // where the filter believes it, nothing telling for 30 cycles (a corridor whose walls are
        // unknown), then a fix of the position each cycle (σ 0.02).
        let params = FilterParams {
            gps_sigma: 0.02,
            ..lossy()
        };
        let mut hypotheses = Hypotheses::new(
            PoseFilter::new(START, 0.01, 0.01, params.clone()),
            params.command_loss,
        );
        let mut truth = PoseFilter::new(START, 0.01, 0.01, params);
        for k in 0..40 {
            truth.predict(
                if k == 0 { 0.0 } else { 0.15 },
                if k == 0 { 0.0 } else { 0.15 },
                false,
            );
            hypotheses.predict(0.15, 0.15, false, true);
            if k >= 30 {
                let (x, y) = (truth.pose().x, truth.pose().y);
                hypotheses.update(|f| f.update_position(x, y));
            } else if k == 29 {
                assert!(hypotheses.weighing(), "weighed until told apart");
            }
            hypotheses.end_cycle();
        }
        let error = hypotheses.main().pose().x - truth.pose().x;
        assert!(error.abs() < 0.01, "{error}");
        assert!(!hypotheses.weighing(), "decided");
    }
}
