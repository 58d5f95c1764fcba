# Table of contents: one entry per section of the source chapter, in its order (under
# Lagrange's equations: Hamilton's principle, the conservation laws and how to set up a
# Lagrangian, which the chapter uses without a section of their own; under the kinds of
# constraint: non-holonomic constraints and integrability, beyond the chapter), then the
# applications and exercises, the interactive notebooks and the reference pages.
format: jb-book
root: book/intro
parts:
  - caption: The chapter
    numbered: true
    chapters:
      - file: book/coordinates
      - file: book/virtual_work
      - file: book/lagrange_equations
        sections:
          - file: book/hamilton_principle
          - file: book/conservation_laws
          - file: book/setting_up
      - file: book/metric_tensor
      - file: book/constraints
        sections:
          - file: book/nonholonomic
  - caption: Applications and exercises
    chapters:
      - file: book/applications/index
        sections:
          - file: book/applications/gravity
          - file: book/applications/spring
          - file: book/applications/two_body
          - file: book/applications/atwood
          - file: book/applications/small_oscillations
      - file: book/applications/exercises
        sections:
          - file: book/applications/exercises_moving_support
          - file: book/applications/exercises_hoop
          - file: book/applications/exercises_cart
          - file: book/applications/exercises_spherical
          - file: book/applications/exercises_cone
          - file: book/applications/exercises_nonholonomic
          - file: book/applications/exercises_constraint_forces
          - file: book/applications/exercises_set_up
          - file: book/applications/exercises_rolling_and_work
  - caption: Interactive notebooks
    chapters:
      - file: book/interactive/index
        sections:
          - file: book/interactive/pendulum
          - file: book/interactive/double_pendulum
          - file: book/interactive/spring
          - file: book/interactive/two_body
          - file: book/interactive/atwood
          - file: book/interactive/hoop
  - caption: Reference
    chapters:
      - file: book/errata
      - file: book/notation
      - file: book/api
      - file: book/bibliography
