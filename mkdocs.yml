# The documentation site: `make docs` builds it into build/site with `mkdocs build --strict`.
site_name: diffkin
site_description: Differential kinematics of serial manipulators, in C++, Python and Java
docs_dir: docs
site_dir: build/site
strict: true
exclude_docs: |
  hooks/

theme:
  name: material
  features:
    - content.code.copy
    - navigation.sections
    - navigation.top

hooks:
  - docs/hooks/diffkin_docs.py

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
      dedent_subsections: true

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            allow_inspection: true
            extensions:
              - docs/hooks/nanobind_signatures.py
              - docs/hooks/cross_references.py
            docstring_style: google
            show_root_heading: true
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            heading_level: 2

validation:
  nav:
    omitted_files: info  # a page written since the nav was last edited builds, outside the nav
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn

nav:
  - Home: index.md
  - Getting started:
      - Python: getting-started/python.md
      - C++: getting-started/cpp.md
      - Java: getting-started/java.md
      - MATLAB and Octave: getting-started/matlab.md
      - The diffkin command: cli.md
      - Pictures: pictures.md
      - The viewer: viewer.md
  - Conventions: conventions.md
  - Bad input, limits and threads: robustness.md
  - Which Jacobian do I have?: which-jacobian.md
  - Every link, and any point on it: frames.md
  - Joints and joint variables: joints.md
  - The lesson, worked and checked: lesson.md
  - The lesson's errata: errata.md
  - Analysis: analysis.md
  - Resolved rates and inverse kinematics: ik.md
  - Symbolic Jacobians and code generation: symbolic.md
  - Sweeps on Dask: sweeps.md
  - SIMD levels and threads: simd.md
  - Performance: performance.md
  - API reference: api.md
  - The conformance protocol: conformance.md
  - Contributing: contributing.md
