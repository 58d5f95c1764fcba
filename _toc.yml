# Table of contents: one entry per section of the source chapter, in its order,
# then the applications, the interactive notebooks and the reference pages.
format: jb-book
root: book/intro
parts:
  - caption: The chapter
    numbered: true
    chapters:
      - file: book/coordinates
      - file: book/virtual_work
      - file: book/lagrange_equations
      - file: book/metric_tensor
      - file: book/constraints
  - caption: Reference
    chapters:
      - file: book/errata
      - file: book/notation
      - file: book/api
      - file: book/bibliography
