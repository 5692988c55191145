package io.github.diffkin;

/** Denavit–Hartenberg convention (spec/CONVENTIONS.md, section 6.2). */
public enum DHConvention implements Names.Named {
    /** {@code A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)}; joint {@code i} moves about {@code z_{i-1}}. */
    STANDARD("standard"),
    /** Craig's {@code A_i = Rx(alpha_i) Tx(a_i) Rz(theta_i) Tz(d_i)}; joint {@code i} moves about {@code z_i}. */
    MODIFIED("modified");

    private final String id;

    DHConvention(String id) {
        this.id = id;
    }

    /** @return the name used in model files, {@code "standard"} or {@code "modified"} */
    @Override
    public String id() {
        return id;
    }

    /**
     * @param id {@code "standard"} or {@code "modified"}
     * @return the convention of that name
     * @throws DiffkinException {@code unknown_convention} for any other name
     */
    public static DHConvention of(String id) {
        return Names.choice(values(), id, "unknown_convention", "convention");
    }
}
