"""What the claim checks share: the class iterator (``classes``), the one trajectory reader
(``trajectory``), the partition's pieces (``pieces``), End Block passes and paths
(``passes``, ``endblock``), the closed rectangle (``rectangle``), the slope sweeps Sections
4.3 and 4.4 share (``slope_sweeps``), searches over pipes
(``pipes``), the replay of counterexamples (``replay``) and the one Z3-query helper
(``z3query``)."""
