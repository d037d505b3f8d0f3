"""Capture campaigns: sweeps and Monte-Carlo dispersions of a scenario, on all
local cores by default or on a ``dask.distributed`` cluster.

    from postcapture import campaign
    c = campaign.load_campaign("envelope", ["payload.bodies[0].mass=2000"])  # a shipped name or a path
    outcome = campaign.run_campaign(c, "out/envelope")     # results.parquet
    campaign.write_report(c, campaign.read_results(outcome.results), "out/envelope")

The file format is described in ``postcapture.campaign.spec``, the
distributions in ``postcapture.campaign.sampling``, the metrics in
``postcapture.campaign.metrics`` and the table in ``postcapture.campaign.table``.
"""

from .cases import retained, write_case  # noqa: F401
from .execute import Outcome, run_campaign, run_case  # noqa: F401
from .report import metric_ranges, write_report  # noqa: F401
from .spec import (SHIPPED, Campaign, CampaignError, campaign_path, load_campaign, parse_campaign,  # noqa: F401
                   shipped_campaigns)
from .table import read as read_results  # noqa: F401
