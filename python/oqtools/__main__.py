"""`python -m oqtools COMMAND ...`: the console entry without the installed `oqtools` script."""
import sys

from .cli import main

sys.exit(main())
