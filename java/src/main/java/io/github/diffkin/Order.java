package io.github.diffkin;

/**
 * Row order of a twist or Jacobian (spec/CONVENTIONS.md, section 2). Reordering swaps the
 * two 3-row blocks and changes nothing else.
 */
public enum Order implements Names.Named {
    /** {@code (omega, v)}: the lesson, Modern Robotics, MATLAB. The default. */
    WV("wv"),
    /** {@code (v, omega)}: Pinocchio, roboticstoolbox, KDL, pytorch_kinematics. */
    VW("vw");

    private final String id;

    Order(String id) {
        this.id = id;
    }

    /** @return the name used in files and in the other languages, {@code "wv"} or {@code "vw"} */
    @Override
    public String id() {
        return id;
    }

    /** @return the first row of the angular half in this order: 0 for WV, 3 for VW */
    public int angular() {
        return this == WV ? Twist.ANGULAR : Twist.LINEAR;
    }

    /** @return the first row of the linear half in this order: 3 for WV, 0 for VW */
    public int linear() {
        return this == WV ? Twist.LINEAR : Twist.ANGULAR;
    }

    /**
     * @param id {@code "wv"} or {@code "vw"}
     * @return the order of that name
     * @throws DiffkinException {@code unknown_order} for any other name
     */
    public static Order of(String id) {
        return Names.choice(values(), id, "unknown_order", "order");
    }
}
