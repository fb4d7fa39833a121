site_name: pilesim
site_description: The discharge of a 2-D granular pile through a hole in its floor, reproduced
docs_dir: docs
site_dir: site
theme: readthedocs
nav:
  - Home: index.md
  - The model: model.md
  - The paper, reproduced: reproduction.md
  - Beyond the paper: beyond.md
  - Verification: verification.md
  - Performance: performance.md
  - On a cluster: cluster.md
  - Architecture: architecture.md
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - toc:
      permalink: true
  - tables
