"""The one exception type for mistakes a user can fix (bad scene, bad option, missing file).

Library code raises it; the CLI prints its message as one line on stderr and exits with status 2.
"""


class WhittedError(Exception):
    """A user-facing error: the message names the file, element or parameter and what is wrong."""
