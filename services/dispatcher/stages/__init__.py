"""The admission stages, one concern each (Alertmanager's notify stages): `incident`, `routing`,
`mute` (inhibition, silences), `alarm`, `honesty`, `retire`. `services.dispatcher.pipeline` composes them."""
