# The documentation site: `pip install '.[docs]' && mkdocs serve` (or `mkdocs build --strict`).
# The user guide (README.md), the spec and datasheet formats (the JSON Schemas) and the CLI
# reference (the argparse parser) are generated at build time by docs/hooks.py.
site_name: gyroreq
site_description: Balanced inertial-sensor requirements for strapdown INS initial alignment
docs_dir: docs
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy

hooks:
  - docs/hooks.py

exclude_docs: |
  /README.md
  /*.py
  __pycache__/

nav:
  - Home: index.md
  - The model: model.md
  - Architecture: architecture.md
  - Spec format: spec-format.md
  - Datasheet format: datasheet-format.md
  - CLI reference: cli.md
  - API reference: api.md

validation:
  nav:
    omitted_files: info  # a new page outside the nav is still built (and links to it checked)
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            extensions:
              - docs/griffe_roles.py:SphinxRoles
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
