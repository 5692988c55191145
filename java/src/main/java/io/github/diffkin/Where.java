package io.github.diffkin;

/** Where a value sits, for error messages: the source (file) and the field path in it. */
record Where(String source, String path) {
    /** The root of a source, or of a call when {@code source} is null. */
    static Where root(String source) {
        return new Where(source, "");
    }

    /** @return the path of field {@code name} below this one */
    Where at(String name) {
        return new Where(source, path.isEmpty() ? name : path + "." + name);
    }

    /** @return the path of element {@code i} of this array */
    Where index(int i) {
        return new Where(source, path + "[" + i + "]");
    }

    DiffkinException error(String code, String message) {
        return new DiffkinException(code, this + ": " + message);
    }

    @Override
    public String toString() {
        String at = path.isEmpty() ? "(top level)" : path;
        return source == null || source.isEmpty() ? at : source + ": " + at;
    }
}
