"""Capture campaigns: sweeps and Monte-Carlo dispersions of a scenario, on all
local cores by default or on a ``dask.distributed`` cluster.

    from postcapture import campaign
    c = campaign.load_campaign("envelope.toml")
    outcome = campaign.run_campaign(c, "out/envelope")     # results.parquet
    campaign.write_report(c, campaign.read_results(outcome.results), "out/envelope")

The file format is described in ``postcapture.campaign.spec``, the
distributions in ``postcapture.campaign.sampling``, the metrics in
``postcapture.campaign.metrics`` and the table in ``postcapture.campaign.table``.
"""

from pathlib import Path

from ..files import shipped_names, shipped_or_path
from .cases import retained, write_case  # noqa: F401
from .execute import Outcome, run_campaign, run_case  # noqa: F401
from .report import metric_ranges, write_report  # noqa: F401
from .spec import Campaign, CampaignError, load_campaign, parse_campaign  # noqa: F401
from .table import read as read_results  # noqa: F401

SHIPPED = Path(__file__).resolve().parent.parent / "campaigns"


def shipped_campaigns() -> list[str]:
    """Names of the campaign files shipped with the package (e.g. ``envelope``)."""
    return shipped_names(SHIPPED)


def campaign_path(name_or_path) -> Path:
    """The file of a shipped campaign name or a path; ValueError if neither exists."""
    return shipped_or_path(name_or_path, SHIPPED, "campaign")
