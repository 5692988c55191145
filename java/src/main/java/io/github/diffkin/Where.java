package io.github.diffkin;

/**
 * Where a value sits, for error messages: the source (file) and the field path in it. The
 * path is a chain of steps, spelt out only when a message needs it.
 *
 * @param source the file or source, or null
 * @param parent the enclosing value, or null at the root
 * @param step   {@code .name} or {@code [i]} below {@code parent}, or null at the root
 */
record Where(String source, Where parent, String step) {
    /** The root of a source, or of a call when {@code source} is null. */
    static Where root(String source) {
        return new Where(source, null, null);
    }

    /** @return the path of field {@code name} below this one */
    Where at(String name) {
        return new Where(source, this, parent == null ? name : "." + name);
    }

    /** @return the path of element {@code i} of this array */
    Where index(int i) {
        return new Where(source, this, "[" + i + "]");
    }

    DiffkinException error(String code, String message) {
        return new DiffkinException(code, this + ": " + message);
    }

    /** @return the field path, for example {@code dh.joints[2].alpha}; empty at the root */
    String path() {
        return parent == null ? "" : parent.path() + step;
    }

    @Override
    public String toString() {
        String at = parent == null ? "(top level)" : path();
        return source == null || source.isEmpty() ? at : source + ": " + at;
    }
}
