site_name: pandapen
site_description: A Franka arm that draws with a pen, on Pinocchio.
docs_dir: docs
site_dir: out/site
strict: true
exclude_docs: |
  *.py
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src, cli, urdf]
          options:
            docstring_style: google
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - mkdocs-click
nav:
  - Home: index.md
  - The seed's task:
      - The circle and its checks: seed.md
      - Reproducing the homework: reproducing-the-homework.md
      - The derivation: derivation.md
  - Drawing:
      - Draw anything: draw.md
      - Drawing in detail: drawing.md
      - Where the board goes: place.md
      - Placement in detail: placement.md
      - Time-optimal and safe: timing.md
      - The physics replay: simulate.md
      - Watch it draw: animation.md
  - On a robot:
      - The studio, in a browser: studio.md
      - Find the board: locate.md
      - Run it: execute.md
      - The robot in detail: robot.md
  - Reference:
      - Command line: cli.md
      - Commands: reference/cli.md
      - Library: library.md
      - Library reference: reference/api.md
      - Conventions: conventions.md
      - Layout: layout.md
      - Performance: performance.md
