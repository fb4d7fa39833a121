# The default study: minutes on 2 cores.  Paper scale: config/paper.yaml.
# Only this study's own choices are written here; every other value takes its
# default from the package (docs/model.md lists them, config/schema.yaml
# describes each key) and results/config_used.yaml records the resolved whole.
lengths: [25, 50, 75]
widths: {min: 1.0, max: 7.0, step: 0.5}
piles: {25: 48, 50: 32, 75: 32}
chunk_size: 16
seed: 2010

figures:
  fig2: {widths: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}
