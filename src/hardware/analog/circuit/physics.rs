//! The physics of one instance, apart from the network on it: the
//! fixed-pattern draws (counter-based, per synapse and column), the weight
//! grid, the drift law (Arrhenius acceleration, age factor, the drifted
//! weight) and the programming headroom.

use super::*;

/// Programming error the bias rows and the layer-1 scaling leave room for,
/// in total programming sigmas: a weight programmed at most `weight_max -
/// 5 sigma` clips with probability below 3e-7.
pub const PROGRAM_HEADROOM_SIGMAS: f64 = 5.0;

/// Boltzmann's constant, eV per kelvin.
pub const BOLTZMANN_EV_PER_K: f64 = 8.617_333_262e-5;

/// A standard normal from a seeded generator: `rand_distr`'s
/// `StandardNormal`, the 256-layer ziggurat of Marsaglia and Tsang (2000)
/// with Doornik's (2005) tail. About 99 % of draws take one `next_u64` and
/// no libm call, where the Box-Muller draw it replaced took two and a
/// `cos`, a `ln` and a `sqrt` (a quarter of an analog step's time). The
/// draws are value-stable within `rand_distr` 0.6 (the rand project's
/// policy); `Cargo.lock` pins the version.
#[inline]
pub fn gaussian(rng: &mut SplitMix64) -> f64 {
    use rand_distr::Distribution;
    rand_distr::StandardNormal.sample(rng)
}

/// A 64-bit hash of `words` (SplitMix64's finaliser, chained).
pub(super) fn hash(words: &[u64]) -> u64 {
    let mut h = 0x6A09_E667_F3BC_C909u64;
    for &w in words {
        h = SplitMix64::new(h ^ w).next_u64();
    }
    h
}

/// What a fixed-pattern draw is for (part of its hash).
#[derive(Clone, Copy)]
pub(super) enum Draw {
    Programming = 1,
    Drift = 2,
    NeuronGain = 3,
    NeuronOffset = 4,
    ProgrammingColumn = 5,
    DriftColumn = 6,
}

/// The fixed-pattern effects of one chip instance: standard normal draws,
/// scaled by the chip file's sigmas where they are used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FixedPattern {
    seed: u64,
}

pub(super) fn array_word(a: ArrayKind) -> u64 {
    match a {
        ArrayKind::Input => 0,
        ArrayKind::Feedback => 1,
    }
}

impl FixedPattern {
    /// The pattern of the instance with `seed`.
    pub fn new(seed: u64) -> Self {
        FixedPattern {
            seed: hash(&[seed, 0x5041_5454]),
        }
    }

    fn draw(&self, what: Draw, words: [u64; 4]) -> f64 {
        let mut r = SplitMix64::new(hash(&[
            self.seed,
            what as u64,
            words[0],
            words[1],
            words[2],
            words[3],
        ]));
        gaussian(&mut r)
    }

    fn synapse_words(s: Synapse) -> [u64; 4] {
        [
            s.chip as u64,
            array_word(s.array),
            s.row as u64,
            s.column as u64,
        ]
    }

    /// Programming error of a synapse, in units of its sigma.
    pub fn programming_error(&self, s: Synapse) -> f64 {
        self.draw(Draw::Programming, Self::synapse_words(s))
    }

    /// Programming error common to a column of an array, in sigmas.
    pub fn programming_column(&self, chip: usize, array: ArrayKind, column: usize) -> f64 {
        self.draw(
            Draw::ProgrammingColumn,
            [chip as u64, array_word(array), column as u64, 0],
        )
    }

    /// Direction (and size, in sigmas) of a synapse's random drift.
    pub fn drift_direction(&self, s: Synapse) -> f64 {
        self.draw(Draw::Drift, Self::synapse_words(s))
    }

    /// Direction (in sigmas) of a column's common drift.
    pub fn drift_column(&self, chip: usize, array: ArrayKind, column: usize) -> f64 {
        self.draw(
            Draw::DriftColumn,
            [chip as u64, array_word(array), column as u64, 0],
        )
    }

    /// Gain error of a neuron, in sigmas.
    pub fn neuron_gain(&self, chip: usize, column: usize) -> f64 {
        self.draw(Draw::NeuronGain, [chip as u64, column as u64, 0, 0])
    }

    /// Input-referred offset of a neuron, in sigmas.
    pub fn neuron_offset(&self, chip: usize, column: usize) -> f64 {
        self.draw(Draw::NeuronOffset, [chip as u64, column as u64, 0, 0])
    }
}

/// `x.round()` (ties away from zero, the sign of zero kept) without the
/// libm call that baseline x86-64 makes of it: below `2^52` in magnitude
/// the truncation through `i64` and the fraction `x - t` are exact, so the
/// tie test is exact; beyond, and for NaN, `f64::round` itself.
#[inline]
pub fn round_half_away(x: f64) -> f64 {
    const LIMIT: f64 = 4_503_599_627_370_496.0; // 2^52
    if x.is_nan() || x.abs() >= LIMIT {
        return x.round();
    }
    let t = ((x as i64) as f64).copysign(x);
    // The fraction has the sign of `x`: a tie or more moves one away from
    // zero; otherwise adding a zero of `t`'s sign keeps `t` (and its sign).
    // Written as a select, not branches: the DAC's and ADC's fractions
    // fall either side of a half at random.
    let d = x - t;
    let step = if d.abs() >= 0.5 { 1.0 } else { 0.0 };
    t + f64::copysign(step, x)
}

/// `x` on the symmetric grid of `step` with `levels` per side: the
/// quantised value and whether it was clipped. Ties round away from zero.
pub fn quantise_symmetric(x: f64, step: f64, levels: f64) -> (f64, bool) {
    let k = round_half_away(x / step);
    if k > levels {
        (levels * step, true)
    } else if k < -levels {
        (-levels * step, true)
    } else {
        (k * step, false)
    }
}

/// How much faster the weights age at `temperature_c` than at
/// `reference_c`: `exp(Ea / k (1 / T_ref - 1 / T))`, temperatures in kelvin.
pub fn arrhenius_factor(activation_energy_ev: f64, reference_c: f64, temperature_c: f64) -> f64 {
    let t_ref = reference_c + 273.15;
    let t = temperature_c + 273.15;
    (activation_energy_ev / BOLTZMANN_EV_PER_K * (1.0 / t_ref - 1.0 / t)).exp()
}

/// The drift law's age factor at `age_years` and `temperature_c`: 0 when
/// freshly programmed, 1 at one year at the reference temperature.
pub fn drift_age_factor(drift: &DriftSpec, age_years: f64, temperature_c: f64) -> f64 {
    let t = age_years.max(0.0)
        * arrhenius_factor(
            drift.activation_energy_ev,
            drift.reference_temperature_c,
            temperature_c,
        );
    match drift.law {
        DriftLaw::Linear => t,
        DriftLaw::SquareRoot => t.sqrt(),
        DriftLaw::LogTime => {
            let tau = drift.log_time_constant_years;
            (t / tau).ln_1p() / (1.0 / tau).ln_1p()
        }
    }
}

/// The age (years) at which the drift law reaches the factor `f` at
/// `temperature_c`: the inverse of [`drift_age_factor`] (0 for `f <= 0`).
pub fn age_for_drift_factor(drift: &DriftSpec, f: f64, temperature_c: f64) -> f64 {
    if f.is_nan() || f <= 0.0 {
        return 0.0;
    }
    let t = match drift.law {
        DriftLaw::Linear => f,
        DriftLaw::SquareRoot => f * f,
        DriftLaw::LogTime => {
            let tau = drift.log_time_constant_years;
            tau * (f * (1.0 / tau).ln_1p()).exp_m1()
        }
    };
    t / arrhenius_factor(
        drift.activation_energy_ev,
        drift.reference_temperature_c,
        temperature_c,
    )
}

/// The state the weights have drifted to: an age, the temperature they aged
/// at, and a scale of the chip file's drift rates (1 = as the file says; a
/// study of the reprogramming interval over the drift rate varies it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DriftCondition {
    /// Years since programming.
    pub age_years: f64,
    /// Temperature, degrees Celsius.
    pub temperature_c: f64,
    /// Multiplies the decay and the random drift sigmas.
    pub rate_scale: f64,
}

impl DriftCondition {
    /// Fresh weights at the chip file's operating temperature.
    pub fn fresh(spec: &AnalogArraySpec) -> Self {
        DriftCondition {
            age_years: 0.0,
            temperature_c: spec.drift.operating_temperature_c,
            rate_scale: 1.0,
        }
    }
}

/// A drifted weight: `w` as programmed, its standard-normal drift draws
/// (own, column), the age factor `f` (rate scale included). Charge loss
/// shrinks towards zero and stops there.
pub fn drifted_weight(spec: &AnalogArraySpec, w: f64, z: f64, z_column: f64, f: f64) -> f64 {
    let d = &spec.drift;
    w * (1.0 - d.decay_at_one_year * f).max(0.0)
        + spec.weight_max
            * (d.synapse_sigma_fs_at_one_year * z + d.column_sigma_fs_at_one_year * z_column)
            * f
}

/// The headroom below `weight_max` that the bias rows and the layer-1
/// scaling keep for programming error: [`PROGRAM_HEADROOM_SIGMAS`] total
/// programming sigmas, at most half the full scale.
pub fn program_headroom(spec: &AnalogArraySpec) -> f64 {
    (PROGRAM_HEADROOM_SIGMAS * spec.programming_sigma()).min(0.5 * spec.weight_max)
}
