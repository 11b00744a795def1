"""The exceptions dppo raises: every error of the module is a dppo.Error, and also the builtin
exception a Python user would expect (a bad value is a ValueError, a wrong type a TypeError), so
`except ValueError` keeps working. The texts are the CLI's: the argument or key, the file where
there is one, and what was expected."""


class Error(Exception):
    """Any error raised by dppo."""


class ConfigError(Error, ValueError):
    """A config file or override: names the file or source, the key and what was expected."""


class ArgumentError(Error, ValueError):
    """An argument's value: out of its range, not finite, a wrong shape."""


class ArgumentTypeError(Error, TypeError):
    """An argument of the wrong type (a float where an integer is expected, numpy for torch)."""


class StateError(Error, RuntimeError):
    """A call in the wrong state: step() before reset(), any call after close()."""


class LibraryError(Error, RuntimeError):
    """The library failed: a damaged or missing file, MuJoCo, LibTorch."""


def typed(function):
    """`function` with pybind11's TypeError for arguments it cannot convert as an
    ArgumentTypeError: the signatures it takes, without the repr of what it was given."""
    import functools

    @functools.wraps(function)
    def call(*args, **kwargs):
        try:
            return function(*args, **kwargs)
        except TypeError as error:
            text = str(error)
            if isinstance(error, Error) or "incompatible" not in text:
                raise
            raise ArgumentTypeError(text.split("\n\nInvoked with")[0]) from None
    return call
