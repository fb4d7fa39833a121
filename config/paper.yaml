# The paper's statistics (Magalhaes, Moreira & Atman): about a million discharges.
# Everything not written here takes the package default (results/config_used.yaml).
lengths: [25, 50, 75, 100, 125]
widths: {min: 1.0, max: 7.0, step: 0.2, refine: null}  # the paper's grid: no refinement (the default's would merge in)
piles: {25: 10000, 50: 10000, 75: 5000, 100: 5000, 125: 1000}
chunk_size: 100
seed: 2010
figures:
  fig1: {length: 75}
  fig2: {length: 75, widths: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}
