# What the paper reports, as it prints it: the reference of results/paper_comparison.csv, one claim
# per entry of `claims`, each with the section and the words it tests (docs/reproduction.md, "The
# referee's table: the rules, claim by claim").  Change a value here (with its source) and only the
# comparison is rerun.
citation: >-
  Magalhães, Moreira & Atman, "Catastrophic regime in the discharge of a granular pile",
  Phys. Rev. E (2010).
version: 2

# Grains per pile after deposition, N_L (Sec. III).  `printed` is the paper's text; `step` the
# rounding of its last printed digit (a uniform error of sd step / sqrt(12) on the value, and the
# interval [error - step/2, error + step/2] the printed "+-" stands for).  The "+-" is read as the
# pile-to-pile spread, so the error of the paper's mean is spread / sqrt(samples), with the samples
# its figures state (10k, 10k, 5k, 5k, 1k).
grains_per_pile:
  - {L: 25, value: 30.0, error: 10.0, step: 10.0, error_kind: spread, samples: 10000, printed: "(3 ± 1) × 10"}
  - {L: 50, value: 190.0, error: 30.0, step: 10.0, error_kind: spread, samples: 10000, printed: "(1.9 ± 0.3) × 10²"}
  - {L: 75, value: 500.0, error: 50.0, step: 10.0, error_kind: spread, samples: 5000, printed: "(5.0 ± 0.5) × 10²"}
  - {L: 100, value: 950.0, error: 70.0, step: 10.0, error_kind: spread, samples: 5000, printed: "(9.5 ± 0.7) × 10²"}
  - {L: 125, value: 1600.0, error: 100.0, step: 100.0, error_kind: spread, samples: 1000, printed: "(1.6 ± 0.1) × 10³"}

# The regimes of F(s) at L = 75 (Fig. 2, 5 000 piles), read on the paper's 0.2 grid: the printed
# value stands for the interval value +- 0.1 (a resolution: uniform, sd 0.2 / sqrt(12)).
regime_boundaries:
  - {name: w1, L: 75, value: 2.9, error: 0.1, error_kind: resolution, samples: 5000, printed: "2.9d",
     what: "a second (large) scale appears in F(s)"}
  - {name: w2, L: 75, value: 4.0, error: 0.1, error_kind: resolution, samples: 5000, printed: "4.0d",
     what: "the small avalanches are gone (catastrophic regime)"}

# Fig. 5: the linear fit of w_c(L) in 1/L; its "+-" is read as a standard error, on top of the
# rounding of its last digit.
critical_width_infinity: {value: 5.0, error: 0.1, step: 0.1, error_kind: standard_error, printed: "(5.0 ± 0.1)d"}

# One entry per claim, in the order of the table.  `role`: calibrated (the calibration rule's target,
# never counted as a prediction) or prediction.
claims:
  - name: grains_per_pile
    title: "N_L, the grains per pile"
    role: calibrated
    section: Sec. III
    words: "The average number of particles remaining in the pile after the deposition is, respectively: N25 = (3 ± 1) × 10, …"
  - name: grains_spread
    title: "the spread of N_L"
    role: prediction
    section: Sec. III
    words: "N25 = (3 ± 1) × 10, … (the “±” read as the pile-to-pile spread)"
  - name: exponential_below_w1
    title: "F(s) a single exponential below w₁"
    role: prediction
    section: Sec. III, Fig. 2
    L: 75
    below_w: 2.9
    words: "Below w = 2.9d, the distribution follows a single exponential law over the entire range of the simulational data (Fig. 2: “on L = 75d piles”)"
  - name: w1
    title: "w₁ = 2.9: a second scale appears"
    role: prediction
    section: Sec. III
    words: "From w = 2.9d to w = 4.0d, the distribution starts to flatten … revealing the existence of two characteristic sizes"
  - name: w2
    title: "w₂ = 4.0: the small avalanches are gone"
    role: prediction
    section: Sec. III
    words: "Above w = 4.0d, the flatten region extends to the left, and the first exponential decay is no longer observed"
  - name: coexistence
    title: "collapse and clog coexist between w₁ and w₂"
    role: prediction
    section: Sec. III
    L: 75
    between: [2.9, 4.0]
    words: "In this intermediate regime, the pile either collapse or the granular flow is readily blocked by an arch"
  - name: step
    title: "⟨h⟩/L tends to a step"
    role: prediction
    section: Sec. III, Fig. 3
    words: "the graphs approximate to the step function as the system size increases"
  - name: peak_moves_right
    title: "the σ_h peak moves right"
    role: prediction
    section: Sec. III, Fig. 4
    words: "As the system size increases, the peak center moves to the right"
  - name: critical_width_grows
    title: "w_c grows with L"
    role: prediction
    section: Sec. III, Fig. 5
    words: "… the wc grows with L"
  - name: finite_limit
    title: "w_c tends to a finite value"
    role: prediction
    section: abstract; Sec. IV
    words: "finite-size analysis indicates that the critical orifice width converges to a finite value (abstract); wc tends to a finite value as the system size increases (Sec. IV)"
  - name: critical_width_infinity
    title: "w_c(∞) = 5.0 ± 0.1"
    role: prediction
    section: Sec. III, Fig. 5
    words: "assumes the value of wc = (5.0 ± 0.1)d when L tends to infinity (Fig. 5: “the line is a linear fit”)"
  - name: no_soc
    title: "no SOC: the avalanches' size is set by w"
    role: prediction
    section: abstract; Sec. IV
    below_w: 2.5
    words: "there is no evidence of SOC in the statistics of discharge avalanches … the discharge avalanches have a characteristic size which depends on the orifice width (Sec. IV)"
