"""The one exception of diffkin (spec/CONVENTIONS.md §9)."""


class DiffkinError(ValueError):
    """Invalid input to diffkin.

    ``str(error)`` says where (file, field path, joint), what was expected and what came;
    ``error.code`` is the stable code of spec/CONVENTIONS.md §9, e.g. ``"not_rigid"``.
    """

    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code = code

    def __reduce__(self) -> tuple[type, tuple[str, str]]:
        """Pickles with its code, so that an error raised in a worker process (Dask,
        multiprocessing) arrives whole."""
        return (type(self), (self.code, str(self)))
