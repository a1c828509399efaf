import sys

from knowbot.cli import main

sys.exit(main())
