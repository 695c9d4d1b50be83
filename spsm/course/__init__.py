"""The course: the notebooks copied out of the installed package for a student to run."""
