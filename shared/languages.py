"""The languages Sayso speaks and writes (SAYSO_LANGUAGE, and SAYSO_ZONE_LANGUAGES per zone): for each,
its CAP `<language>` code (RFC 3066) and the espeak-ng voice that reads it. Pure configuration; the
words themselves are data beside the code that says them (the reasoner's message templates, the
dispatcher's `data/locale.yaml`)."""

from __future__ import annotations

from dataclasses import dataclass

from shared.contracts import LANGUAGES, Language
from shared.ids import check_id
from shared.keyvalues import parse_key_values


@dataclass(frozen=True)
class LanguageInfo:
    code: Language
    name: str  # in English, for prompts and logs
    cap: str  # CAP 1.2 `<language>` (RFC 3066)
    voice: str  # espeak-ng voice (`espeak-ng --voices=<code>` lists it)


INFO: dict[Language, LanguageInfo] = {
    "en": LanguageInfo("en", "English", "en-US", "en"),
    "es": LanguageInfo("es", "Spanish", "es-ES", "es"),
    "fr": LanguageInfo("fr", "French", "fr-FR", "fr"),
    "de": LanguageInfo("de", "German", "de-DE", "de"),
}


def check_language(value: str, setting: str = "SAYSO_LANGUAGE") -> Language:
    """`value` as a language code, or a sentence naming the setting and the codes there are."""
    try:
        return _language_code(value)
    except ValueError as exc:
        raise ValueError(f"{setting}: {exc}") from None


def _language_code(value: str) -> Language:
    code = value.strip().lower()
    for known in LANGUAGES:
        if code == known:
            return known
    raise ValueError(f"{value!r} is not a language Sayso speaks; choose one of {', '.join(LANGUAGES)}")


def _zone_language(zone: str, code: str) -> tuple[str, Language]:
    return check_id(zone, "zone"), _language_code(code)


def parse_zone_languages(value: str) -> dict[str, Language]:
    """`lobby=es,kitchen=fr` → {"lobby": "es", "kitchen": "fr"}; a sentence for anything else."""
    return parse_key_values(value, "SAYSO_ZONE_LANGUAGES", "ZONE=LANGUAGE (e.g. lobby=es)", _zone_language)


@dataclass(frozen=True)
class Languages:
    """Which language each zone speaks: its entry in the zone map, else the site's language."""

    default: Language = "en"
    zones: tuple[tuple[str, Language], ...] = ()

    @classmethod
    def of(cls, default: str, zone_map: str) -> Languages:
        return cls(check_language(default), tuple(sorted(parse_zone_languages(zone_map).items())))

    def for_zone(self, zone: str) -> Language:
        return dict(self.zones).get(zone, self.default)

    def used(self) -> list[Language]:
        """Every language some zone speaks, the site's first."""
        found: list[Language] = [self.default]
        for _, code in self.zones:
            if code not in found:
                found.append(code)
        return found
