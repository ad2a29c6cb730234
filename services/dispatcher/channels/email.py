"""Email over SMTP (aiosmtplib): the subject carries criticality and hazard, the heatmap overlay is
attached where there is one, and a CAP document when the recipient is coordination."""

from __future__ import annotations

from email.message import EmailMessage

import aiosmtplib

from services.dispatcher.channels.base import NotifyContext, NotifyError, message_text, subject_line
from services.dispatcher.locale import words
from shared.contracts import Decision, Delivery
from shared.languages import INFO
from shared.settings import Settings


def addresses(value: str) -> list[str]:
    return [a.strip() for a in value.split(",") if a.strip()]


def compose(sender: str, to: list[str], decision: Decision, ctx: NotifyContext) -> EmailMessage:
    msg = EmailMessage()
    msg["From"] = sender
    msg["To"] = ", ".join(to)
    msg["Subject"] = subject_line(decision, ctx)
    msg["X-Sayso-Incident"] = decision.incident_id or ""
    w, d = words(decision.language).labels, decision
    says = words(decision.language)
    msg.set_content(
        "\n".join(
            [
                message_text(d, ctx),
                "",
                f"{w['robot']}: {d.robot_id}   {w['zone']}: {d.zone} ({d.location_type})",
                f"{w['hazard']}: {says.hazard(d.hazard)}   {w['criticality']}: {says.level(d.criticality)}   "
                f"{w['risk']}: {d.risk_score:g}/10",
                f"{w['time']}: {d.time_sensitivity.value}   {w['feasibility']}: {d.feasibility.value}",
                f"{w['people']}: {d.people_count}" + (f"   {w['vulnerable']}" if d.vulnerable_present else ""),
                f"{w['source']}: {d.source.value}   {w['incident']}: {d.incident_id or '-'}",
                *([f"{w['why']}: {d.rationale}"] if d.rationale else []),
            ]
        )
    )
    msg["Content-Language"] = INFO[d.language].cap
    if ctx.overlay_jpeg:
        msg.add_attachment(ctx.overlay_jpeg, maintype="image", subtype="jpeg", filename="heatmap-overlay.jpg")
    if ctx.cap_xml:
        msg.add_attachment(ctx.cap_xml.encode(), maintype="application", subtype="cap+xml", filename="alert.cap.xml")
    return msg


class EmailNotifier:
    def __init__(self, settings: Settings, to: str, *, with_cap: bool = False) -> None:
        self.settings = settings
        self.to = addresses(to)
        self.with_cap = with_cap

    def target(self) -> str:
        return ", ".join(self.to)

    async def notify(self, delivery: Delivery, decision: Decision, ctx: NotifyContext) -> None:
        s = self.settings
        assert s.smtp_host is not None
        if self.with_cap and ctx.cap_xml is None:
            raise NotifyError("no CAP document for this delivery", recoverable=False)
        msg = compose(s.email_from, self.to, decision, ctx)
        msg["Message-ID"] = f"<{delivery.idempotency_key.replace(':', '.')}@sayso>"  # same key → same id
        try:
            await aiosmtplib.send(
                msg, hostname=s.smtp_host, port=s.smtp_port, username=s.smtp_username,
                password=s.smtp_password.get_secret_value() if s.smtp_password else None,
                start_tls=s.smtp_starttls, timeout=s.delivery_timeout_s,
            )
        except aiosmtplib.SMTPRecipientsRefused as exc:
            # 4xx (mailbox busy, greylisting) may pass later; 5xx (no such user) will not.
            codes = [r.code for r in exc.recipients]
            said = "; ".join(f"{r.recipient}: {r.code} {r.message}" for r in exc.recipients)
            raise NotifyError(f"mail server refused {self.target()} ({said})",
                              recoverable=bool(codes) and all(c < 500 for c in codes)) from exc
        except aiosmtplib.SMTPResponseException as exc:
            # 4xx is temporary (greylisting, full queue), 5xx permanent.
            raise NotifyError(f"mail server said {exc.code} {exc.message}", recoverable=exc.code < 500) from exc
        except (aiosmtplib.SMTPException, OSError, TimeoutError) as exc:
            raise NotifyError(f"mail server {s.smtp_host}:{s.smtp_port} unreachable: {exc}", recoverable=True) from exc
