"""`POST /v1/deliveries/{id}/retry`: re-drive a dead letter (the same idempotency key, a new retry
window). 404 for an unknown id, 409 for a delivery that is not dead-lettered (or whose channel is no
longer configured), each with a sentence; 202 with the delivery, now pending, otherwise."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fastapi import APIRouter

from services.dispatcher.engine import Dispatcher, RedriveRefused
from shared.http import GUARDED, ApiError
from shared.ids import InvalidId, check_id


def build_deliveries_router(ready: Callable[[], Dispatcher]) -> APIRouter:
    router = APIRouter(prefix="/v1", tags=["dispatcher"], dependencies=GUARDED)

    @router.post("/deliveries/{delivery_id}/retry", status_code=202)
    async def retry_delivery(delivery_id: str) -> dict[str, Any]:
        d = ready()
        try:
            check_id(delivery_id, "delivery_id")
        except InvalidId as exc:
            raise ApiError(400, str(exc), field="delivery_id") from exc
        try:
            delivery = await d.redrive(delivery_id)
        except RedriveRefused as exc:
            raise ApiError(exc.status, str(exc), field="delivery_id" if exc.status == 404 else None) from exc
        return delivery.model_dump(mode="json")

    return router
