package io.github.diffkin;

/** Form of a product-of-exponentials description (spec/CONVENTIONS.md, section 6.1). */
public enum PoeForm implements Names.Named {
    /** {@code T_chain(q) = e^{[S_1] q_1} ... e^{[S_n] q_n} M}, screws in the base frame at home. */
    SPACE("space"),
    /** {@code T_chain(q) = M e^{[B_1] q_1} ... e^{[B_n] q_n}}, screws in the end-effector frame at home. */
    BODY("body");

    private final String id;

    PoeForm(String id) {
        this.id = id;
    }

    /** @return the name used in model files, {@code "space"} or {@code "body"} */
    @Override
    public String id() {
        return id;
    }

    /**
     * @param id {@code "space"} or {@code "body"}
     * @return the form of that name
     * @throws DiffkinException {@code unknown_form} for any other name
     */
    public static PoeForm of(String id) {
        return Names.choice(values(), id, "unknown_form", "form");
    }
}
