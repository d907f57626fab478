"""`python3 -m eyecontact_review …`: the same as the eyecontact-review command."""

import sys

from eyecontact_review.cli import main

sys.exit(main())
