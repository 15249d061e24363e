"""The instructor's side of the labs: release student versions, grade submissions.

The command line (``course-lab release`` and ``course-lab grade``, see
:mod:`course_lib.cli`) is built from these modules:

- :mod:`.notebooks` — reading labs (strictly) and submissions (any file at all),
  and what cells declare in their metadata (exercise and grade ids)
- :mod:`.solutions` — solution regions and their ``NotImplementedError`` placeholders
- :mod:`.release` — the student version of a lab
- :mod:`.prepare` — matching a submission's cells to the lab's and putting the
  instructor's checks in, giving the notebook that is run
- :mod:`.run` — running that notebook with nbval in a fresh folder, within time limits
- :mod:`.recorder` — the pytest plugin that records each cell's outcome during the run
- :mod:`.processes` — ending every process a run started
- :mod:`.grade` — points and status of each submission, several at a time
- :mod:`.gradebook` — the CSV gradebook and the feedback files
"""

from .grade import CheckResult, SubmissionGrade, grade_submission, grade_submissions
from .gradebook import feedback_folder, submission_labels, write_feedback, write_gradebook
from .notebooks import Lab, LabError, load_lab
from .release import ReleaseError, release_labs
from .run import RunOptions

__all__ = [
    "CheckResult", "Lab", "LabError", "ReleaseError", "RunOptions", "SubmissionGrade",
    "feedback_folder", "grade_submission", "grade_submissions", "load_lab", "release_labs",
    "submission_labels", "write_feedback", "write_gradebook",
]
