"""``python -m replication.campaign``: :func:`replication.campaign.runner.main`."""

import sys

from .runner import main

sys.exit(main())
