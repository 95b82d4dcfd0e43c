"""Why an operator cannot run, said where Blender shows it."""


def poll_message(cls, why):
    """For an operator's ``poll``: ``why`` ("" when it can run) becomes the
    tooltip's reason (``poll_message_set``, Blender 3.0+). Returns whether
    the operator can run, so ``poll`` may end ``return poll_message(cls, why)``."""
    if why and hasattr(cls, "poll_message_set"):
        cls.poll_message_set(why)
    return not why
