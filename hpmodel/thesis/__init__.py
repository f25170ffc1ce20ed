"""The thesis in its own subpackage: what belongs to Sundaresan (2018) alone.

``values``          the values it reports (Tables 3.3-3.6, 4.1-4.4, sections 3.2, 4.3, 4.5), with sources
``chapter4``        its chapter-4 runs and the readings it leaves unstated
``identification``  the values it leaves unstated, identified from its tables with the project's fits
``errata``          where its printed equations differ from the derivation (the generated report)
``reproduce``       every reproduced table and figure, and the report setting each value beside ours

The general modules of :mod:`hpmodel` name the physics; these name the thesis' sections.
"""
