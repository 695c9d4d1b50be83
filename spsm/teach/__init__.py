"""The course for a teacher: ``write_nbgrader_course`` (the course as nbgrader assignments, their autograded cells
the course's own checks; ``nbgrader_course.py``) and ``grade_submissions`` (a class's notebooks graded by the same
checks without nbgrader; ``grader.py``, its table in ``grade_table.py``).  ``cells.py`` reads the notebooks'
exercises, ``solution.py`` marks their answers, ``verdict.py`` is the check as a graded cell runs it."""

from . import grade_table
from .grader import grade_submissions
from .nbgrader_course import write_nbgrader_course

__all__ = ["grade_submissions", "grade_table", "write_nbgrader_course"]
