"""proofs_check: every claim of the paper, formalized and decided at run time."""
