"""A trial's parameter as a command-line override (the sweeper's jobs, the search report's
best trial). Imports nothing of Optuna."""


def override_text(key: str, value) -> str:
    """``key=value`` as an override Hydra parses back to the same value: booleans as
    true/false, floats in full (repr), a choice such as ``[64,64]`` as it was written."""
    if isinstance(value, bool):
        return f"{key}={str(value).lower()}"
    if isinstance(value, float):
        return f"{key}={value!r}"
    return f"{key}={value}"
