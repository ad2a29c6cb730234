"""Honest messages: a message names only what happens.

A reasoner cannot know what this deployment will send, so its text (templates, an LLM) may say "staff
have been notified" where no mail server or webhook is configured. This stage runs after routing and
muting, when it is known what goes out:

- each recipient the decision names that has no configured channel at all is recorded as a
  suppression with reason `not_configured` (and the setting that would route it);
- every claim that someone was, is being or will be notified, called or is on the way is taken out of
  the message, and one short accurate sentence is added when remote (staff) or coordination
  (responders) deliveries were actually routed. Speech, the light's text, mail and webhooks are all
  rendered from this final message.
"""

from __future__ import annotations

import re

from services.dispatcher.locale import words
from services.dispatcher.stages.plan import Admission, Plan, PlanKind
from shared.contracts import CHANNELS_BY_RECIPIENT, Language, Recipient, SuppressionReason
from shared.policy import Level

MAX_MESSAGE = 600  # the contracts' MessageText bound

HOW_TO_CONFIGURE = {
    Recipient.NEARBY: "no nearby channel is available",
    Recipient.REMOTE: ("no remote channel is configured: set SAYSO_SMTP_HOST and SAYSO_EMAIL_REMOTE_TO (email) "
                       "or SAYSO_WEBHOOK_REMOTE_URL (webhook)"),
    Recipient.COORDINATION: ("no coordination channel is configured: set SAYSO_COORDINATION_URL (API call and "
                             "CAP) or SAYSO_SMTP_HOST and SAYSO_EMAIL_COORDINATION_TO (CAP by mail)"),
}

# What the dispatcher says instead, by what was routed: (remote, coordination) → sentence.
ROUTED_NOTE = {
    (True, True): "Staff and responders are being notified.",
    (True, False): "Staff are being notified.",
    (False, True): "Responders are being alerted.",
}
# When nothing instructive is left once the claims are out (the whole message was a claim).
PLAIN_INSTRUCTION = {
    Level.LOW: "Please check this area.",
    Level.MEDIUM: "Please take care and keep clear of this area.",
    Level.HIGH: "Please move away from this area now.",
}

# -- the phrasing families ----------------------------------------------------------------------

_HELPER = (r"(?:staff(?:\s+members?)?|security(?:\s+(?:staff|personnel|officers?|guards?|team))?|responders?|help|"
           r"assistance|paramedics|medics|(?:an\s+)?ambulances?|(?:the\s+)?police|officers?|guards?|"
           r"first[ -]aid(?:ers)?|emergency\s+services|(?:the\s+)?fire\s+(?:brigade|service|department)|"
           r"firefighters|maintenance|cleaners|(?:the\s+|a\s+)?(?:duty\s+)?(?:supervisors?|managers?)|"
           r"(?:the\s+)?(?:response|on-call|cleaning|maintenance)\s+(?:team|staff)|(?:the\s+)?security\s+team|"
           r"(?:a\s+)?(?:members?\s+of\s+staff|staff\s+members?)|(?:the\s+)?team|(?:the\s+)?operators?|"
           r"(?:the\s+)?(?:control\s+room|front\s+desk|reception|authorities|caretaker)|(?:a\s+)?(?:nurse|doctor)s?|"
           r"(?:the\s+)?lifeguards?|someone|somebody|(?:a\s+)?responder)")
_NOTIFIED = (r"(?:notified|called|alerted|informed|contacted|dispatched|summoned|paged|told|warned|"
             r"sent\s+for|sent|requested|asked\s+to\s+come|made\s+aware)")
_NOTIFYING = (r"(?:notif(?:y|ying)|call(?:ing)?|alert(?:ing)?|inform(?:ing)?|contact(?:ing)?|dispatch(?:ing)?|"
              r"summon(?:ing)?|pag(?:e|ing)|send(?:ing)?|request(?:ing)?|report(?:ing)?)")
_FLAGS = re.IGNORECASE

CLAIMS = [
    # "staff have been notified", "security has been called", "help is being requested",
    # "maintenance will be informed", "an alert has been sent"
    re.compile(r"\b(?:has|have|had)\s+(?:\w+\s+){0,2}?been\s+" + _NOTIFIED + r"\b"
               r"|\b(?:is|are|was|were)\s+(?:\w+\s+){0,1}?(?:being\s+)?" + _NOTIFIED + r"\b"
               r"|\b(?:will|'ll|shall)\s+(?:\w+\s+){0,1}?be\s+" + _NOTIFIED + r"\b", _FLAGS),
    # "help is on the way", "security is coming", "responders are en route"
    re.compile(r"\b" + _HELPER + r"\s+(?:is|are|'s|'re|will\s+be)\s+(?:now\s+|already\s+)?"
               r"(?:coming|on\s+(?:the|their|its|his|her)\s+way|en\s+route|arriving|being\s+sent|here\s+soon)\b",
               _FLAGS),
    # "staff will arrive shortly", "help will be with you soon"
    re.compile(r"\b" + _HELPER + r"\s+(?:will|'ll|shall)\s+(?:\w+\s+)?(?:arrive|come|attend|respond|"
               r"be\s+(?:here|there|with\s+you))\b", _FLAGS),
    # "I have alerted security", "I'm calling for help", "we will notify staff", "Sayso has notified security"
    re.compile(r"\b(?:I|I've|I'm|I'll|we|we've|we're|we'll|Sayso|the\s+robot)\s+"
               r"(?:(?:have|has|am|are|will|just|already|now|also)\s+)*(?:" + _NOTIFIED + "|" + _NOTIFYING + r")"
               r"\s+(?:for\s+|to\s+)?(?:the\s+)?" + _HELPER + r"\b", _FLAGS),
    # "Alerting staff now.", "Calling for help."
    re.compile(r"^\s*(?:now\s+)?(?:notifying|calling|alerting|informing|contacting|paging|summoning|"
               r"sending\s+for)\s+(?:for\s+)?" + _HELPER + r"\b", _FLAGS),
    # "Security notified."
    re.compile(r"^\s*" + _HELPER + r"(?:\s+and\s+" + _HELPER + r")?\s+" + _NOTIFIED + r"\s*$", _FLAGS),
]
# "and wait for responders", "until help arrives": true only when someone is in fact being told, so
# taken out (the words alone, the rest of the clause stays) when no one is.
WAITING = re.compile(r"(?:\s*\band\s+)?\bwait(?:ing)?\s+(?:here\s+)?for\s+(?:the\s+)?" + _HELPER + r"\b"
                     r"(?:\s+to\s+arrive)?|\s*\buntil\s+(?:the\s+)?" + _HELPER
                     + r"\s+(?:arrives?|comes?|gets?\s+here)\b", _FLAGS)
_ONLY_HELPERS = re.compile(r"^\s*(?:both\s+)?" + _HELPER + r"(?:\s*(?:,|and|&)\s*" + _HELPER + r")*\s*$", _FLAGS)
# Words that continue a clause whose subject was in the part before ("...notified and are coming").
_CONTINUATION = re.compile(r"^\s*(?:is|are|was|were|will|'ll|has|have|can|should|shall|would)\b", _FLAGS)
_SENTENCE = re.compile(r"[^.!?]+[.!?]*|[.!?]+")
_SEPARATORS = re.compile(r"(\s*[;,:]\s*|\s+[—–-]\s+)")
_CONJUNCTION = re.compile(r"\s+(?:and|so|but|while|as)\s+", _FLAGS)
_LEADING_CONJUNCTION = re.compile(r"^(?:and|so|but|also|then|while|as)\s+", _FLAGS)


def _tidy(clause: str) -> str:
    """What is left once words are taken out: no double spaces, no "Please and ...", no dangling "and"."""
    clause = re.sub(r"\s{2,}", " ", clause).strip()
    clause = re.sub(r"^((?:please\s+)?)(?:and|so|but|or)\s+", r"\1", clause, flags=_FLAGS)
    return re.sub(r"\s+(?:and|so|but|or)$", "", clause, flags=_FLAGS)


def _is_claim(text: str) -> bool:
    return any(p.search(text) for p in CLAIMS)


def _strip_clause(clause: str, waiting_is_claim: bool) -> str:
    """The clause without its claim: drop the parts (split at "and", "so", ...) that make one, with the
    helper nouns that were their subject ("Security and responders have been called") and the verb
    phrases that continue them ("...have been notified and are coming")."""
    if waiting_is_claim:
        clause = _tidy(WAITING.sub("", clause))
    if not _is_claim(clause):
        return clause
    parts = _CONJUNCTION.split(clause)
    kept: list[str] = []
    dropped_last = False
    for part in parts:
        if _is_claim(part) or (dropped_last and _CONTINUATION.match(part)):
            dropped_last = True
            continue
        dropped_last = False
        kept.append(part)
    kept = [p for p in kept if not _ONLY_HELPERS.match(p)]
    if len(kept) == len(parts):  # the claim spans a conjunction: drop the whole clause
        return ""
    return " and ".join(p.strip() for p in kept if p.strip())


def strip_claims(message: str, *, waiting_is_claim: bool = True) -> str:
    """The message without claims that someone was, is being or will be told, called or is coming."""
    out: list[str] = []
    for sentence in _SENTENCE.findall(message):
        body = sentence.rstrip(".!? \t\n")
        end = sentence[len(body):].strip() or "."
        pieces = _SEPARATORS.split(body)
        kept: list[tuple[str, str]] = []  # (separator before it, clause)
        for i in range(0, len(pieces), 2):
            clause = _strip_clause(pieces[i], waiting_is_claim).strip()
            if clause:
                kept.append((pieces[i - 1] if i else "", clause))
        if not kept:
            continue
        first = _LEADING_CONJUNCTION.sub("", kept[0][1])
        if not re.search(r"\w", first):
            continue
        text = first[:1].upper() + first[1:] + "".join(sep + clause for sep, clause in kept[1:])
        out.append(text + end)
    return " ".join(out).strip()


def routed_note(remote: bool, coordination: bool, language: Language = "en") -> str:
    said = words(language).routed
    return {(True, True): said.both, (True, False): said.remote, (False, True): said.coordination}.get(
        (remote, coordination), "")


def honest_message(message: str, *, remote: bool, coordination: bool, level: Level, language: Language = "en") -> str:
    """What to say: the claims out, one accurate sentence in when remote / coordination is routed (in the
    message's language; the claims are recognised in English). Always 1 to MAX_MESSAGE characters, and
    the same when applied twice."""
    text = strip_claims(message, waiting_is_claim=not (remote or coordination)) or words(language).plain[level]
    note = routed_note(remote, coordination, language)
    if not note:
        return text[:MAX_MESSAGE]
    room = MAX_MESSAGE - len(note) - 1
    if len(text) > room:
        cut = text[:room].rsplit(" ", 1)[0].rstrip(" ,;:—–-")
        text = (cut or text[: room - 1]) + "."
    return f"{text} {note}"


def honesty_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    if plan.announce and plan.kind is not PlanKind.RESOLVED:
        for recipient in d.recipients:
            if not any(ch in ctx.enabled for ch in CHANNELS_BY_RECIPIENT[recipient]):
                plan.suppress(SuppressionReason.NOT_CONFIGURED, f"{recipient.value}: {HOW_TO_CONFIGURE[recipient]}",
                              recipient=recipient)
    routed = {rcp for _, rcp in plan.routes}
    message = honest_message(d.message, remote=Recipient.REMOTE in routed,
                             coordination=Recipient.COORDINATION in routed, level=d.criticality, language=d.language)
    if message != d.message:
        d.message = message
        if plan.entry is not None:
            plan.entry.message = message[:600]
    return plan
