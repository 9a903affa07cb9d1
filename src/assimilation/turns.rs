//! Turns of the historical wind, and whether a forecast forgets its learned wind offsets at them.
//!
//! A forecast that continues a loop carries the wind offsets the loop learned; they relax toward
//! the prior on `--wind-memory-min` ([`crate::assimilation::memory`]). That memory is one time
//! scale for every error. But when the weather changes regime (a frontal passage; the paper's
//! mean wind turns at 30, 60 and 90 min), an error that belonged to the regime is stale at once:
//! Table I's direction error is θ × factor, 114° before A's 60-min turn and 30° after it. An
//! error that belongs to the place (scenario D's smooth field) is not.
//!
//! Which kind the loop faced, it saw for itself: its shift test
//! ([`crate::assimilation::ensrf::recentre_on_shift`]) logs when a channel's measurements leave the
//! members' spread, which is when that channel's error jumped (in A and C the true wind turned at
//! 30 min while the error went from 18° to 114°). An error that jumped once, right after a turn of
//! the historical wind, is one that changes with the weather; a shift away from every turn is the
//! filter catching up with a drift, and is not counted. In `auto`, when the loop's state sits just
//! after a turn of the historical wind that it has not re-learned (no shift of the channel since:
//! the UAVs had not yet measured the new wind), the forecast starts with that channel's global
//! offset redrawn around zero instead of the old regime's correction at full strength, with the
//! spread of a regime's error that the loop's jumps measured ([`regime_sd`]). The global offset is
//! what jumped (the shift test moves it); the lattice holds the error of the place and keeps
//! relaxing on its memory. A channel whose error never jumped keeps its memory, and so does a state
//! without a log.
//!
//! Later turns, inside the forecast, are left to the wind memory in `auto`: by then the offsets
//! have relaxed part of the way, and Table I's errors keep their sign across turns (A: +114° →
//! +30° → +10°), so a relaxed offset is often nearer the new error than the prior's zero.
//! Redrawing the evidenced channel there too helped forecasts issued 15 min before a turn and
//! cost those issued on or after one, with the 30-min wind memory as with the 15-min one
//! (development seeds; docs/assimilation.md). `yes` does it.
//!
//! A turn is detected on the historical forecast's own wind: its mean direction over the domain
//! changes by more than [`TURN_DEG`] within [`TURN_SPAN_MIN`].

use crate::assimilation::ensrf::wrap_angle;
use crate::field::Field;

/// A turn: the historical wind's mean direction changes by more than this within [`TURN_SPAN_MIN`],
/// degrees. The paper's regime changes are 50–150° in the truth; in the historical fields they are
/// 28–153° in A, B and D (A's 90-min turn, × 0.6 of 50°, is the smallest) and 21–73° in C (× 1.4
/// takes the first, 45° → 285°, to 63° → 39°: 21–29° on the seeds looked at). Away from the turns
/// the 10-min change of the domain's mean direction stays under 5° in all four scenarios (the
/// 10-min redraws move a lattice node by 5° σ, D's smooth error field drifts; the fields of 44
/// loops, seeds 5, 6, 8, 11–14 and 21–24; docs/assimilation.md). 12° sits between the two.
pub const TURN_DEG: f64 = 12.0;

/// The span over which a change counts as one turn, min: a front that rotates the wind by 90°
/// over 20 min is a turn; the slow drift of a smooth field over an hour is not.
pub const TURN_SPAN_MIN: f64 = 10.0;

/// A turn this recent at the loop's state, with no shift of the channel since, is one the loop
/// has not re-learned yet: the forecast forgets at its start, min (the shift test needs a few
/// measurements of the new wind; its window is 2 min, and a UAV measures once a minute).
pub const AFTER_TURN_MIN: f64 = 10.0;

/// A shift is evidence of an error that changes with the weather only when the loop logged it
/// within [`AFTER_TURN_MIN`] after a turn of the historical wind (from a minute before it: the
/// turns are whole minutes). A shift away from any turn is the filter catching up with a drift or
/// with noise (a −7° direction shift at 19.4 min in one loop of scenario D, whose error belongs
/// to the place), not a regime change.
pub const SHIFT_BEFORE_TURN_MIN: f64 = 1.0;

/// Points sampled per side of the domain for the mean direction.
const SAMPLES_PER_SIDE: usize = 5;

/// Channels the shift test watches, as the loop logs them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShiftChannel {
    Ros,
    Direction,
    Speed,
}

impl ShiftChannel {
    pub const ALL: [ShiftChannel; 3] = [ShiftChannel::Ros, ShiftChannel::Direction, ShiftChannel::Speed];

    pub fn name(self) -> &'static str {
        match self {
            ShiftChannel::Ros => "ros",
            ShiftChannel::Direction => "direction",
            ShiftChannel::Speed => "speed",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == s)
    }
}

/// One shift the loop's test found: its channel, the minute of the measurement and how far it
/// moved the members.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Shift {
    pub channel: ShiftChannel,
    pub t_min: f64,
    /// The innovation: ln R factor, degrees of direction, or m/s of speed.
    pub jump: f64,
}

/// `forecast --forget-at-turns`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TurnMode {
    /// Forget a wind channel at the start when the state sits just after a turn the loop has
    /// not re-learned and the loop's error of that channel jumped once at a turn (its shift test
    /// found a shift of it within 10 min after one).
    Auto,
    /// Forget both wind channels at such a start and at every turn inside the forecast.
    Yes,
    /// Never: the offsets relax on --wind-memory-min only.
    No,
}

/// The mean direction (radians) of `wind` over a grid of points of the square `origin` +
/// [0, size]² at `t_min`.
fn mean_direction(wind: &dyn Field, origin: (f64, f64), size_m: f64, t_min: f64) -> f64 {
    let (mut s, mut c) = (0.0, 0.0);
    for i in 0..SAMPLES_PER_SIDE {
        for j in 0..SAMPLES_PER_SIDE {
            let f = |k: usize| (k as f64 + 0.5) / SAMPLES_PER_SIDE as f64 * size_m;
            let a = wind.value(origin.0 + f(i), origin.1 + f(j), t_min);
            if a.is_finite() {
                s += a.sin();
                c += a.cos();
            }
        }
    }
    s.atan2(c)
}

/// The whole minutes in [0, `to_min`] at which the historical wind (`wind`, radians, either
/// convention) turns: the first minute of each run of minutes whose mean direction differs from
/// that of [`TURN_SPAN_MIN`] before (or of minute 0) by more than [`TURN_DEG`]. At most one per
/// [`TURN_SPAN_MIN`] by construction of the runs; bounded by the caller's horizon.
pub fn historical_turns_min(wind: &dyn Field, origin: (f64, f64), size_m: f64, to_min: f64) -> Vec<f64> {
    if !(to_min >= 1.0) || !(size_m > 0.0) {
        return Vec::new();
    }
    let last = to_min.floor() as usize;
    let dirs: Vec<f64> = (0..=last).map(|t| mean_direction(wind, origin, size_m, t as f64)).collect();
    let span = TURN_SPAN_MIN as usize;
    let mut turns = Vec::new();
    let mut turning = false;
    for t in 1..=last {
        let now = wrap_angle(dirs[t] - dirs[t.saturating_sub(span)]).abs().to_degrees() > TURN_DEG;
        if now && !turning {
            turns.push(t as f64);
        }
        turning = now;
    }
    turns
}

/// When a forecast forgets each wind channel, and why (what `forecast.json` → `wind_turns`
/// says).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TurnPlan {
    pub mode: TurnMode,
    /// The historical wind's turns up to the loop's state, min.
    pub loop_turns_min: Vec<f64>,
    /// Its turns after the state and up to the forecast's end, min.
    pub forecast_turns_min: Vec<f64>,
    /// The shifts the loop logged (None: a state written before they were logged).
    pub loop_shifts: Option<Vec<Shift>>,
    /// The minutes at which the global direction offset is redrawn (at the start for
    /// a turn the loop had not yet re-learned).
    pub direction_forget_min: Vec<f64>,
    /// The same for the speed offsets.
    pub speed_forget_min: Vec<f64>,
    /// The spread the direction offset is redrawn with, degrees: the regime error's the loop's
    /// jumps measured ([`regime_sd`]; None: the prior's).
    pub direction_redraw_sd_deg: Option<f64>,
    /// The same for the speed offset, m/s.
    pub speed_redraw_sd_m_per_s: Option<f64>,
    /// One sentence: which evidence decided.
    pub reason: String,
}

impl Default for TurnPlan {
    fn default() -> Self {
        Self::none()
    }
}

impl TurnPlan {
    /// Nothing forgotten at turns (a forecast with no learned parameters).
    pub fn none() -> Self {
        TurnPlan {
            mode: TurnMode::No,
            loop_turns_min: Vec::new(),
            forecast_turns_min: Vec::new(),
            loop_shifts: None,
            direction_forget_min: Vec::new(),
            speed_forget_min: Vec::new(),
            direction_redraw_sd_deg: None,
            speed_redraw_sd_m_per_s: None,
            reason: "no learned wind offsets".into(),
        }
    }

    pub fn forgets_anything(&self) -> bool {
        !self.direction_forget_min.is_empty() || !self.speed_forget_min.is_empty()
    }
}

/// The spread of a regime's error of `channel`, from the jumps the loop logged of it:
/// RMS(jump) / √2. A jump is the difference of two regimes' errors; if each regime draws its
/// error independently with spread σ, a jump has spread σ√2. (A's +94–98° gives 67–69°; B's
/// 10–12°, 7–8°: B's errors are small, and the prior's 15° was too wide for them.) None without
/// a jump of it.
pub fn regime_sd(shifts: &[Shift], channel: ShiftChannel) -> Option<f64> {
    let j: Vec<f64> = shifts.iter().filter(|s| s.channel == channel && s.jump.is_finite()).map(|s| s.jump).collect();
    (!j.is_empty()).then(|| (j.iter().map(|x| x * x).sum::<f64>() / j.len() as f64 / 2.0).sqrt())
}

/// Decide when a forecast from a loop's state at `state_t_min` to `end_min` forgets its wind
/// offsets. `turns` are the historical wind's over [0, `end_min`]; `shifts` the loop's log.
///
/// In `auto`, a channel is forgotten only if the loop logged a shift of it at a turn
/// ([`SHIFT_BEFORE_TURN_MIN`]); then a turn in the last [`AFTER_TURN_MIN`] before the state that
/// the loop did not already follow with a shift of the channel is forgotten at the start: the
/// loop had not yet re-learned it. The redraw's spread is measured from the shifts at turns.
pub fn plan(mode: TurnMode, turns: &[f64], state_t_min: f64, end_min: f64, shifts: Option<&[Shift]>) -> TurnPlan {
    let loop_turns: Vec<f64> = turns.iter().copied().filter(|&t| t <= state_t_min).collect();
    let forecast_turns: Vec<f64> = turns.iter().copied().filter(|&t| t > state_t_min && t <= end_min).collect();
    let log = shifts.unwrap_or(&[]);
    // the shifts at a turn: the evidence, and what the redraw's spread is measured from
    let at_turn = |s: &Shift| {
        loop_turns.iter().any(|&tau| s.t_min >= tau - SHIFT_BEFORE_TURN_MIN && s.t_min <= tau + AFTER_TURN_MIN)
    };
    let evidence: Vec<Shift> = log.iter().copied().filter(|s| at_turn(s)).collect();
    let decide = |channel: ShiftChannel| -> (bool, String) {
        let unit = match channel {
            ShiftChannel::Direction => "°",
            ShiftChannel::Speed => " m/s",
            ShiftChannel::Ros => " (ln R)",
        };
        match mode {
            TurnMode::No => (false, "--forget-at-turns no".into()),
            TurnMode::Yes => (true, "--forget-at-turns yes".into()),
            TurnMode::Auto => match (shifts, evidence.iter().find(|s| s.channel == channel)) {
                (None, _) => (false, "no shift log (fresh members, or a state written before the log was kept)".into()),
                (Some(_), Some(s)) => (
                    true,
                    format!(
                        "the loop's {} error jumped by {:.1}{unit} at {:.1} min: an error that changes with the weather",
                        channel.name(),
                        s.jump,
                        s.t_min
                    ),
                ),
                (Some(_), None) => match log.iter().find(|s| s.channel == channel) {
                    Some(s) => (
                        false,
                        format!(
                            "the loop's {} error jumped only away from the historical wind's turns (by {:.1}{unit} at {:.1} min): a drift, not a change of regime",
                            channel.name(),
                            s.jump,
                            s.t_min
                        ),
                    ),
                    None => (
                        false,
                        format!("the loop's {} error never jumped in its {} min", channel.name(), crate::limits::fmt(state_t_min)),
                    ),
                },
            },
        }
    };
    let when = |channel: ShiftChannel, forget: bool| -> Vec<f64> {
        if !forget {
            return Vec::new();
        }
        let mut at = Vec::new();
        // a recent turn the loop has not followed with a shift of this channel: at the start
        let pending = loop_turns.iter().any(|&tau| {
            tau > state_t_min - AFTER_TURN_MIN && !log.iter().any(|s| s.channel == channel && s.t_min >= tau)
        });
        if pending {
            at.push(state_t_min);
        }
        // later turns only when told: by then the offsets have relaxed on the wind memory
        if mode == TurnMode::Yes {
            at.extend(forecast_turns.iter().copied());
        }
        at
    };
    let (dir, dir_why) = decide(ShiftChannel::Direction);
    let (speed, speed_why) = decide(ShiftChannel::Speed);
    let (direction_forget_min, speed_forget_min) =
        (when(ShiftChannel::Direction, dir), when(ShiftChannel::Speed, speed));
    let not_fresh = |why: String, forget: bool, at: &[f64]| match forget && at.is_empty() {
        true => format!("{why}, but the state is not just after a turn it had not re-learned"),
        false => why,
    };
    let dir_why = not_fresh(dir_why, dir, &direction_forget_min);
    let speed_why = not_fresh(speed_why, speed, &speed_forget_min);
    let reason = match dir_why == speed_why {
        true => dir_why,
        false => format!("direction: {dir_why}; speed: {speed_why}"),
    };
    let sd_if = |at: &[f64], channel: ShiftChannel| (!at.is_empty()).then(|| regime_sd(&evidence, channel)).flatten();
    TurnPlan {
        mode,
        direction_redraw_sd_deg: sd_if(&direction_forget_min, ShiftChannel::Direction),
        speed_redraw_sd_m_per_s: sd_if(&speed_forget_min, ShiftChannel::Speed),
        direction_forget_min,
        speed_forget_min,
        loop_turns_min: loop_turns,
        forecast_turns_min: forecast_turns,
        loop_shifts: shifts.map(<[Shift]>::to_vec),
        reason,
    }
}

/// [`plan`] for a forecast on historical fields whose wind is `wind` (sampled over `origin` +
/// [0, `size_m`]²), from a state at `state_t_min` to `end_min`.
pub fn plan_on(
    mode: TurnMode,
    wind: &dyn Field,
    origin: (f64, f64),
    size_m: f64,
    state_t_min: f64,
    end_min: f64,
    shifts: Option<&[Shift]>,
) -> TurnPlan {
    let turns = historical_turns_min(wind, origin, size_m, end_min);
    plan(mode, &turns, state_t_min, end_min, shifts)
}

/// One line for stderr: what the forecast does at the historical wind's turns (None: no turn
/// in the forecast and nothing forgotten).
pub fn describe(p: &TurnPlan) -> Option<String> {
    let what = match (p.direction_forget_min.is_empty(), p.speed_forget_min.is_empty()) {
        (true, true) if p.forecast_turns_min.is_empty() => return None,
        (true, true) => {
            return Some(format!(
            "forecast: the learned wind offsets relax on --wind-memory-min through the historical wind's turns at {} \
                 ({}; --forget-at-turns yes redraws them there)",
            list(&p.forecast_turns_min),
            p.reason
        ))
        }
        (false, true) => format!("the direction offsets at {}", list(&p.direction_forget_min)),
        (true, false) => format!("the speed offsets at {}", list(&p.speed_forget_min)),
        (false, false) if p.direction_forget_min == p.speed_forget_min => {
            format!("the direction and speed offsets at {}", list(&p.direction_forget_min))
        }
        (false, false) => format!(
            "the direction offsets at {} and the speed offsets at {}",
            list(&p.direction_forget_min),
            list(&p.speed_forget_min)
        ),
    };
    let spread = |sd: Option<f64>, unit: &str| match sd {
        Some(v) => format!("{v:.1}{unit}, the loop's jumps / √2"),
        None => "the prior's".into(),
    };
    let with = match (p.direction_forget_min.is_empty(), p.speed_forget_min.is_empty()) {
        (false, true) => spread(p.direction_redraw_sd_deg, "°"),
        (true, false) => spread(p.speed_redraw_sd_m_per_s, " m/s"),
        _ => format!("{} and {}", spread(p.direction_redraw_sd_deg, "°"), spread(p.speed_redraw_sd_m_per_s, " m/s")),
    };
    Some(format!(
        "forecast: {what} are redrawn around zero (the global offsets; spread: {with}), at turns of the historical \
         wind ({}; --forget-at-turns)",
        p.reason
    ))
}

fn list(v: &[f64]) -> String {
    v.iter().map(|t| format!("{t} min")).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::paper::{generate, PaperFieldParams};
    use crate::field::Scaled;

    fn shift(channel: ShiftChannel, t_min: f64) -> Shift {
        // A's direction error before and after the 30-min turn: 18° → 114°
        let jump = if channel == ShiftChannel::Direction { 96.0 } else { 0.4 };
        Shift { channel, t_min, jump }
    }

    #[test]
    fn the_papers_regime_changes_are_its_turns_and_its_redraws_are_not() {
        for seed in [1, 2, 3] {
            let f = generate(seed, 6000.0, 120.0, &PaperFieldParams::default());
            let truth = historical_turns_min(f.inputs.wind_toward_rad.as_ref(), (0.0, 0.0), 6000.0, 120.0);
            assert_eq!(truth, vec![30.0, 60.0, 90.0], "seed {seed}");
            // Table I's A (θ × 0.6) and B (× 1.05) turn when the truth does
            for factor in [0.6, 1.05] {
                let h = Scaled { inner: f.inputs.wind_toward_rad.clone(), factor };
                assert_eq!(historical_turns_min(&h, (0.0, 0.0), 6000.0, 120.0), vec![30.0, 60.0, 90.0], "× {factor}");
            }
            // C's × 1.4 takes the 45° → 285° turn to 63° → 39° (399° − 360°): 24° plus the
            // redraw's noise, still a turn
            let c = Scaled { inner: f.inputs.wind_toward_rad.clone(), factor: 1.4 };
            assert_eq!(historical_turns_min(&c, (0.0, 0.0), 6000.0, 120.0), vec![30.0, 60.0, 90.0], "seed {seed}");
        }
        // a steady wind, and a smooth slow drift of 40° over 2 h, do not turn
        let steady = crate::field::Uniform(1.0);
        assert!(historical_turns_min(&steady, (0.0, 0.0), 6000.0, 120.0).is_empty());
        #[derive(Debug)]
        struct Drift;
        impl Field for Drift {
            fn value(&self, _x: f64, _y: f64, t: f64) -> f64 {
                (40.0 * t / 120.0f64).to_radians()
            }
        }
        assert!(historical_turns_min(&Drift, (0.0, 0.0), 6000.0, 120.0).is_empty());
        // across ±π: 175° to −175° is 10°, no turn; to −130° is 55°, one
        #[derive(Debug)]
        struct Step(f64);
        impl Field for Step {
            fn value(&self, _x: f64, _y: f64, t: f64) -> f64 {
                if t < 40.0 {
                    175f64.to_radians()
                } else {
                    self.0.to_radians()
                }
            }
        }
        assert!(historical_turns_min(&Step(-175.0), (0.0, 0.0), 6000.0, 90.0).is_empty());
        assert_eq!(historical_turns_min(&Step(-130.0), (0.0, 0.0), 6000.0, 90.0), vec![40.0]);
        // nothing to sample: no turns, no panic
        assert!(historical_turns_min(&Step(0.0), (0.0, 0.0), 0.0, 90.0).is_empty());
        assert!(historical_turns_min(&Step(0.0), (0.0, 0.0), 6000.0, f64::NAN).is_empty());
    }

    #[test]
    fn a_channel_forgets_at_a_fresh_turn_only_where_the_loops_error_of_it_jumped() {
        let turns = [30.0, 60.0, 90.0];
        // the loop saw its direction error jump 96° right after the 30-min turn; its state at
        // 60 min sits on the next turn, which it has not re-learned
        let log = [shift(ShiftChannel::Ros, 12.0), shift(ShiftChannel::Direction, 30.4)];
        let p = plan(TurnMode::Auto, &turns, 60.0, 120.0, Some(&log));
        assert_eq!(p.loop_turns_min, vec![30.0, 60.0]);
        assert_eq!(p.forecast_turns_min, vec![90.0]);
        assert_eq!(p.direction_forget_min, vec![60.0], "at the start; the 90-min turn is left to the memory");
        assert!(p.speed_forget_min.is_empty(), "no speed shift: the speed error held");
        assert!(p.reason.contains("direction error jumped by 96.0° at 30.4 min"), "{}", p.reason);
        assert!(p.reason.contains("speed error never jumped in its 60 min"), "{}", p.reason);
        // redrawn with the regime error's spread the jump measured: 96° / √2
        assert!((p.direction_redraw_sd_deg.unwrap() - 96.0 / 2f64.sqrt()).abs() < 1e-9);
        assert_eq!(p.speed_redraw_sd_m_per_s, None);
        // a state 5 min after the turn, still not re-learned: the same
        assert_eq!(plan(TurnMode::Auto, &turns, 65.0, 120.0, Some(&log)).direction_forget_min, vec![65.0]);
        // not just after a turn: nothing, and the reason says why
        for t in [50.0, 70.0] {
            let p = plan(TurnMode::Auto, &turns, t, t + 60.0, Some(&log));
            assert!(!p.forgets_anything(), "{p:?}");
            assert!(p.reason.contains("not just after a turn"), "{}", p.reason);
        }
        // ... or re-learned already (a shift after the turn)
        let relearned = [shift(ShiftChannel::Direction, 30.4), shift(ShiftChannel::Direction, 61.0)];
        assert!(!plan(TurnMode::Auto, &turns, 65.0, 120.0, Some(&relearned)).forgets_anything());
        // an R shift is not the wind's; no shift at all (scenario D): memory as before
        for log in [&log[..1], &[]] {
            let p = plan(TurnMode::Auto, &turns, 60.0, 120.0, Some(log));
            assert!(!p.forgets_anything(), "{p:?}");
            assert!(p.reason.contains("direction error never jumped"), "{}", p.reason);
        }
        // a shift away from any turn (scenario D seed 22: −7° at 19.4 min) is a drift, not
        // evidence; beside one at a turn it does not size the redraw either
        let drift = Shift { channel: ShiftChannel::Direction, t_min: 19.4, jump: -7.0 };
        let p = plan(TurnMode::Auto, &turns, 60.0, 120.0, Some(&[drift]));
        assert!(!p.forgets_anything(), "{p:?}");
        assert!(
            p.reason.contains("jumped only away from the historical wind's turns (by -7.0° at 19.4 min)"),
            "{}",
            p.reason
        );
        let both = [drift, shift(ShiftChannel::Direction, 30.4)];
        let p = plan(TurnMode::Auto, &turns, 60.0, 120.0, Some(&both));
        assert_eq!(p.direction_forget_min, vec![60.0]);
        assert!((p.direction_redraw_sd_deg.unwrap() - 96.0 / 2f64.sqrt()).abs() < 1e-9, "{p:?}");
        // the window: from a minute before a turn (whole minutes) to AFTER_TURN_MIN after it
        for (t, counts) in [(28.9, false), (29.1, true), (40.0, true), (40.1, false)] {
            let log = [Shift { t_min: t, ..shift(ShiftChannel::Direction, 0.0) }];
            assert_eq!(
                plan(TurnMode::Auto, &turns, 60.0, 120.0, Some(&log)).forgets_anything(),
                counts,
                "shift at {t}"
            );
        }
        // a state without a log: no evidence
        let p = plan(TurnMode::Auto, &turns, 60.0, 120.0, None);
        assert!(!p.forgets_anything() && p.reason.contains("no shift log"), "{}", p.reason);
        // RMS of several jumps, over √2
        let two = [
            shift(ShiftChannel::Direction, 30.4),
            Shift { channel: ShiftChannel::Direction, t_min: 60.4, jump: -72.0 },
        ];
        assert!((regime_sd(&two, ShiftChannel::Direction).unwrap() - 60.0).abs() < 1e-9, "√((96² + 72²)/4) = 60");
        assert_eq!(regime_sd(&two, ShiftChannel::Speed), None);
        // yes: at the fresh turn and every later one, whatever the log says (with the prior's
        // spread where the log has no jump); no: never
        let p = plan(TurnMode::Yes, &turns, 60.0, 120.0, None);
        assert_eq!((p.direction_redraw_sd_deg, p.speed_redraw_sd_m_per_s), (None, None));
        assert_eq!((p.direction_forget_min.clone(), p.speed_forget_min.clone()), (vec![60.0, 90.0], vec![60.0, 90.0]));
        assert_eq!(plan(TurnMode::Yes, &turns, 50.0, 110.0, None).direction_forget_min, vec![60.0, 90.0]);
        assert!(!plan(TurnMode::No, &turns, 60.0, 120.0, Some(&log)).forgets_anything());
    }

    #[test]
    fn the_line_for_stderr_says_what_is_forgotten_when() {
        let log = [shift(ShiftChannel::Direction, 30.4)];
        let line = describe(&plan(TurnMode::Auto, &[30.0, 60.0], 60.0, 120.0, Some(&log))).unwrap();
        assert!(line.contains("the direction offsets at 60 min are redrawn around zero"), "{line}");
        assert!(line.contains("spread: 67.9°, the loop's jumps / √2"), "{line}");
        let yes = describe(&plan(TurnMode::Yes, &[30.0, 60.0], 60.0, 120.0, Some(&[]))).unwrap();
        assert!(yes.contains("spread: the prior's and the prior's"), "{yes}");
        let keep = describe(&plan(TurnMode::Auto, &[30.0, 60.0], 45.0, 105.0, Some(&[]))).unwrap();
        assert!(keep.contains("relax on --wind-memory-min through the historical wind's turns at 60 min"), "{keep}");
        assert!(describe(&plan(TurnMode::Auto, &[30.0], 45.0, 55.0, Some(&log))).is_none(), "no turn ahead");
    }
}
