# Tests of the analysis module are added here.
