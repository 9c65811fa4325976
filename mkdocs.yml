site_name: formation-cosim
site_description: Block-diagram co-simulation in the FMI style, and the block library of a thesis on formation control of wheeled robots
copyright: Copyright (c) 2026 the formation-cosim authors (MIT licence)
docs_dir: docs
exclude_docs: |
  hooks/
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - toc.follow

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - User guide:
      - Writing a block: writing-a-block.md
      - Testing blocks: testing-blocks.md
      - Blocks as equations and the C backend: equations.md
      - The toolbox: toolbox.md
      - FMU export: fmu-export.md
      - FMU import and coupling: fmu-import.md
      - SSP: ssp.md
      - Sweeps: sweeps.md
      - The command line: command-line.md
  - The thesis:
      - The scenarios: thesis/index.md
      - Chapter 2: thesis/chapter-2.md
      - Chapter 3: thesis/chapter-3.md
      - Chapter 4: thesis/chapter-4.md
      - How the readings were chosen: thesis/readings.md
  - How it is checked: verification.md
  - Benchmarks: benchmarks.md
  - Security: security.md
  - Design notes: design.md
  - API reference:
      - blocks: api/blocks.md
      - blocks.symbolic: api/symbolic.md
      - diagrams: api/diagrams.md
      - fmus: api/fmus.md
      - SSP and sweeps: api/ssp-sweeps.md
  - Changelog: changelog.md

hooks:
  - docs/hooks/cli.py
  - docs/hooks/roles.py

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            show_signature_annotations: false
            separate_signature: true
            merge_init_into_class: true

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.details
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
