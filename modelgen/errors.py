"""The package's own exception types: each carries a message a user can act on."""


class ModelgenError(Exception):
    """Base of every error modelgen raises on purpose; the CLI prints it as one line."""


class ParameterError(ModelgenError):
    """A parameter file or override breaks a rule (names the key and the rule)."""


class DerivationError(ModelgenError):
    """A model's energies do not allow the requested derivation (for example the reduction)."""


class BuildError(ModelgenError):
    """The generated C could not be compiled or loaded."""


class GeneratedFilesError(ModelgenError):
    """The committed generated/ output is missing or stale."""


class ResourceLimitError(ModelgenError):
    """A request would take more memory or steps than the limits allow (names the limit and the need)."""


class PathError(ModelgenError):
    """A path given is not of the kind expected (a folder for a file, a file for a folder) or cannot be written."""


class ClusterError(ModelgenError):
    """A Dask scheduler address is malformed or does not answer."""


class StoreError(ModelgenError):
    """A sweep store holds a file that belongs to another sweep or cannot be used (names the file and the remedy)."""


class StoreWarning(UserWarning):
    """A damaged file of a sweep store was set aside and its speed is computed again."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C stopped the work; the message says what was saved and how to resume."""


class ModelFileError(ParameterError):
    """A model file breaks a rule: it names the file, the section or key, and the rule.

    A ParameterError too, since model-file errors were raised as such before this class existed."""
