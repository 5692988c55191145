package io.github.diffkin;

/** Names of enum constants in files and messages. */
final class Names {
    /** A constant with the lower-case name used in files and in the other languages. */
    interface Named {
        String id();
    }

    private Names() {
    }

    /** @return {@code s} in double quotes, or {@code null} */
    static String quote(String s) {
        return s == null ? "null" : "\"" + s + "\"";
    }

    /** @return {@code "source: "}, or nothing when there is no source */
    static String prefix(String source) {
        return source == null || source.isEmpty() ? "" : source + ": ";
    }

    /**
     * @param where a name or a {@link Where}, spelt out only in the message
     * @return the constant named {@code id}
     * @throws DiffkinException {@code code}, naming {@code where}, the names expected and {@code id}
     */
    static <E extends Named> E choice(E[] values, String id, String code, Object where) {
        StringBuilder expected = new StringBuilder();
        for (int i = 0; i < values.length; i++) {
            if (values[i].id().equals(id)) {
                return values[i];
            }
            expected.append(i == 0 ? "" : i == values.length - 1 ? " or " : ", ").append(quote(values[i].id()));
        }
        throw new DiffkinException(code, where + ": expected " + expected + ", got " + quote(id));
    }
}
