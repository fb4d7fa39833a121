# What the paper reports, as it reports it: the reference of results/paper_comparison.csv.
# Change a value here (with its source) and only the comparison is rerun.
citation: >-
  Magalhães, Moreira & Atman, "Catastrophic regime in the discharge of a granular pile",
  Phys. Rev. E (2010).
version: 1

# Grains per pile after deposition, N_L.  The paper writes N25 = (3 +- 1) x 10, N50 = (1.9 +- 0.3) x 10^2,
# ... (Sec. III, with the five substrate sizes), so N25 = 30 +- 10; its "+-" is
# read as the pile-to-pile spread (a standard error over 10 000 piles would be ~100x smaller),
# so the error of its mean is spread / sqrt(samples).
grains_per_pile:
  - {L: 25, value: 30.0, error: 10.0, error_kind: spread, samples: 10000}
  - {L: 50, value: 190.0, error: 30.0, error_kind: spread, samples: 10000}
  - {L: 75, value: 500.0, error: 50.0, error_kind: spread, samples: 5000}
  - {L: 100, value: 950.0, error: 70.0, error_kind: spread, samples: 5000}
  - {L: 125, value: 1600.0, error: 100.0, error_kind: spread, samples: 1000}

# The regimes of F(s) at L = 75 (Fig. 2, 5 000 piles), read on the paper's 0.2 grid: the
# error is the grid's half step, a resolution (standard deviation step / sqrt(12)).
regime_boundaries:
  - {name: w1, L: 75, value: 2.9, error: 0.1, error_kind: resolution, samples: 5000,
     what: "a second (large) scale appears in F(s)"}
  - {name: w2, L: 75, value: 4.0, error: 0.1, error_kind: resolution, samples: 5000,
     what: "the small avalanches are gone (catastrophic regime)"}

# Fig. 5: the linear fit of w_c(L) in 1/L; its "+-" is read as a standard error.
critical_width_infinity: {value: 5.0, error: 0.1, error_kind: standard_error}

# The qualitative statements, each with the sign of the trend the paper states.
statements:
  - {name: mean_height_steepens, sign: -1,
     what: "<h>/L tends to a step as L grows: the width of its drop (90 % to 10 % of the clogged plateau), a + b/L, goes to 0"}
  - {name: peak_moves_right, sign: 1,
     what: "the sigma_h peak (its sampled maximum) moves to larger w as L grows"}
  - {name: critical_width_grows, sign: -1,
     what: "w_c(L) grows with L (the slope of w_c against 1/L is negative)"}
  - {name: exponential_tails, sign: 1, below_w: 2.9,
     what: "F(s) follows a single exponential law over its whole range (Sec. III, Fig. 2)"}
