"""Capture campaigns: sweeps and Monte-Carlo dispersions of a scenario, on all
local cores by default or on a ``dask.distributed`` cluster.

    from postcapture import campaign
    c = campaign.load_campaign("envelope", ["payload.bodies[0].mass=2000"])  # a shipped name or a path
    outcome = campaign.run_campaign(c, "out/envelope")     # results.parquet
    campaign.write_report(c, campaign.read_results(outcome.results), "out/envelope")

The file format is described in ``postcapture.campaign.spec``, the
distributions in ``postcapture.campaign.sampling``, the metrics in
``postcapture.campaign.metrics`` and the table in ``postcapture.campaign.table``.

Campaigns need the ``campaign`` extra (``pip install 'postcapture[campaign]'``):
pyarrow for the table, scipy for the distributions, tqdm for the progress bar
and, to run on a cluster, dask.distributed.
"""

from .. import extras

# Checked here, before any module of the package imports them, so that a missing
# one is a single line naming the extra rather than a traceback.
extras.require("campaign", "campaigns", "pyarrow", "scipy", "tqdm")

from .cases import retained, write_case  # noqa: F401,E402
from .execute import Outcome, run_campaign, run_case  # noqa: F401,E402
from .report import metric_ranges, write_report  # noqa: F401,E402
from .spec import (SHIPPED, Campaign, CampaignError, campaign_path, load_campaign, parse_campaign,  # noqa: F401,E402
                   shipped_campaigns)
from .table import read as read_results  # noqa: F401,E402
