# Table of contents: one entry per section of the source chapter, in its order.
format: jb-book
root: book/intro
parts:
  - caption: The chapter
    chapters:
      - file: book/coordinates
  - caption: Reference
    chapters:
      - file: book/notation
      - file: book/api
      - file: book/bibliography
