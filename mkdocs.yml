# Documentation site: the pages of docs/ and the API reference from the NumPy docstrings.
# Build: pip install ".[docs]" && mkdocs build --strict   (or: mkdocs serve)
# The build needs no network: no web fonts, no external scripts.
site_name: fsae_mbs
site_description: Full-vehicle multibody simulation of Formula SAE cars on Exudyn, with reduced lap-time layers
docs_dir: docs
site_dir: build/site  # build/ is ignored by git
# Pages as page.html, so the built site also browses straight from disk (file://).
use_directory_urls: false

# The griffe extensions of the API pages are code, not pages.
exclude_docs: |
  _griffe/

theme:
  name: material
  font: false
  features:
    - navigation.sections
    - navigation.top
    - navigation.indexes
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo
      accent: indigo

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            extensions:
              - docs/_griffe/extensions.py:LazyExports
              - docs/_griffe/extensions.py:SphinxRoles
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            show_if_no_docstring: false
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
            members_order: source
            heading_level: 3
            filters: ["!^_"]

markdown_extensions:
  - tables
  - admonition
  - attr_list
  - md_in_html
  - def_list
  - footnotes
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.highlight:
      anchor_linenums: true
  - pymdownx.inlinehilite

validation:
  omitted_files: warn
  not_found: warn
  anchors: warn
  unrecognized_links: warn
  absolute_links: warn

nav:
  - Home: README.md
  - Getting started: getting_started.md
  - Using the package:
      - FSAE procedures and methods: procedures.md
      - Event files: event_files.md
      - Conventions: conventions.md
      - Set-up studies: studies.md
      - Set-up optimisation: optimisation.md
      - Understeer report: understeer_report.md
  - Reference cars:
      - FSAE reference car: fsae_reference.md
      - Calibration: calibration.md
      - F1 reference car: f1_reference.md
  - Model and validation:
      - The full model: model.md
      - Validation: validation.md
  - API reference:
      - api/index.md
      - Package architecture: architecture.md
      - Plug-ins: plugins.md
      - Vehicle, set-up, tyre and kinematics: api/vehicle.md
      - Events and the multibody model: api/events.md
      - Lap simulation and optimal control: api/laps.md
      - Set-up studies: api/studies.md
      - Results and errors: api/results.md
