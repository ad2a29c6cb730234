"""The operator console (`/console`): pages, actions, its own event stream and static files."""

from services.dispatcher.console.routes import build_console_router

__all__ = ["build_console_router"]
