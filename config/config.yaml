# Default study: minutes on 2 cores.  Paper scale: config/paper.yaml.
lengths: [25, 50, 75]
widths: {min: 1.0, max: 7.0, step: 0.5}
piles: {25: 48, 50: 32, 75: 32}
chunk_size: 16
seed: 2010

# pilesim.Params: the paper's contact law (all keys optional; these are the defaults)
params:
  kn: 1000.0
  kt: 750.0
  mu: 0.9
  damping_ratio: 1.0
  clip_tensile: false
  gravity: 1.0
  dt: null          # null: dt_safety x the stability bound of the stiffest two-body mode
  dt_safety: 0.08   # gives dt = 1.03e-3 with the paper's values

# pilesim.deposition.DepositionProtocol (defaults shown)
deposition:
  stationary_window: 10
  stationary_tolerance: 0.02
  min_layers: 20

# pilesim.discharge.DischargeProtocol; arches are only sought where Fig. 1 needs them
discharge:
  detect_arch: false

statistics:
  bootstrap: 1000
  confidence: 0.95
  peak: gaussian
  peak_window: 1.5

figures:
  fig1: {length: 75, widths: [2.2, 4.2, 5.2], pile: 0}
  fig2: {length: 75, widths: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}

# snakemake --cores 2 verification
verification:
  length: 25
  piles: 8
  widths: [1.5, 2.0, 3.0]   # below, near and above the transition at L = 25
  stiff_kn: [1.0e+3, 1.0e+4, 1.0e+5, 1.0e+6]
  kt_over_kn: [0.75, 1.0]
  leaves_out_steps: 20000
  free_fall_length: 25
  seeds: 4
