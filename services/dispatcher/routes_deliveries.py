"""`POST /v1/deliveries/{id}/retry`: re-drive a dead letter (the same idempotency key, a new retry
window). 404 for an unknown id, 409 for a delivery that is not dead-lettered (or whose channel is no
longer configured), each with a sentence; 202 with the delivery, now pending, otherwise."""

# No `from __future__ import annotations` here: FastAPI reads these dependencies' annotations at run time.

from collections.abc import Callable
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Path

from services.dispatcher.engine import Dispatcher, RedriveRefused
from shared.contracts import Delivery
from shared.http import GUARDED, ApiError, checked_id, error_responses
from shared.ids import ID_PATTERN


def _delivery_id(value: Annotated[str, Path(alias="delivery_id", description="a delivery id, as an incident's "
                                                 "`deliveries` list them", json_schema_extra={"pattern": ID_PATTERN})]
                 ) -> str:
    return checked_id(value, "delivery_id")


DeliveryId = Annotated[str, Depends(_delivery_id)]


def build_deliveries_router(ready: Callable[[], Dispatcher]) -> APIRouter:
    router = APIRouter(prefix="/v1", tags=["dispatcher"], dependencies=GUARDED)
    DispatcherDep = Annotated[Dispatcher, Depends(ready)]

    @router.post("/deliveries/{delivery_id}/retry", status_code=202, response_model=None,
                 responses={202: {"model": Delivery, "description": "re-driven: the delivery, pending again"},
                            **error_responses(404, 409)})
    async def retry_delivery(d: DispatcherDep, delivery_id: DeliveryId) -> dict[str, Any]:
        try:
            delivery = await d.redrive(delivery_id)
        except RedriveRefused as exc:
            raise ApiError(exc.status, str(exc), field="delivery_id") from exc
        return delivery.model_dump(mode="json")

    return router
