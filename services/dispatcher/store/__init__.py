"""The dispatcher's store: one API (`Store`, outbox.py), two databases (backends.py): SQLite, the embedded
default (`SAYSO_DB_PATH`), and PostgreSQL (`SAYSO_DB_URL=postgresql://...`) for several dispatchers."""

from services.dispatcher.store.outbox import SCHEMA_VERSION, SeenObservation, Store, StoredDecision, event_no_of
from services.dispatcher.store.schema import ADDED_DELIVERY_COLUMNS
from shared.settings import Settings

__all__ = ["ADDED_DELIVERY_COLUMNS", "SCHEMA_VERSION", "SeenObservation", "Store", "StoredDecision", "event_no_of",
           "open_store"]


def open_store(settings: Settings) -> Store:
    """The store the settings name: SAYSO_DB_URL when set, else the SQLite file SAYSO_DB_PATH."""
    location = settings.db_url.get_secret_value() if settings.db_url is not None else settings.db_path
    return Store(location, sync_full=settings.db_sync_full)
