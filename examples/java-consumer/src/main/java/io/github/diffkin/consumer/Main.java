package io.github.diffkin.consumer;

import io.github.diffkin.Frame;
import io.github.diffkin.ModelLoader;
import io.github.diffkin.Order;
import io.github.diffkin.Robot;
import io.github.diffkin.Workspace;

/**
 * Loads the built-in UR5 from the diffkin jar by name and checks its pose at home against
 * the closed form of its DH table.
 */
public final class Main {
    private Main() {
    }

    public static void main(String[] args) {
        if (!ModelLoader.models().contains("ur5")) {
            throw new AssertionError("the jar lists no ur5 among its models: " + ModelLoader.models());
        }
        Robot ur5 = ModelLoader.load("ur5");
        Workspace ws = ur5.newWorkspace();
        double[] q = new double[ur5.dof()];
        double[] T_w_e = new double[16];
        double[] J_hybrid = new double[6 * ur5.dof()];
        ur5.fk(q, ws, T_w_e);
        ur5.jacobian(q, Frame.HYBRID, Order.WV, ws, J_hybrid);

        // Standard DH (Universal Robots' table) at q = 0: A1 = Tz(d1) Rx(90), A2 = Tx(a2),
        // A3 = Tx(a3), A4 = Tz(d4) Rx(90), A5 = Tz(d5) Rx(-90), A6 = Tz(d6), so
        // p = (a2 + a3, -(d4 + d6), d1 - d5) and the axes are x_e = x, y_e = z, z_e = -y.
        double d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823;
        double[] expected = {
            1, 0, 0, a2 + a3,
            0, 0, -1, -(d4 + d6),
            0, 1, 0, d1 - d5,
            0, 0, 0, 1};
        for (int k = 0; k < 16; k++) {
            if (Math.abs(T_w_e[k] - expected[k]) > 1e-12) {
                throw new AssertionError("T_w_e[" + k + "] = " + T_w_e[k] + ", expected " + expected[k]);
            }
        }
        String where = Main.class.getModule().isNamed() ? "module path" : "class path";
        System.out.printf("java-consumer (%s): %s, %d joints, p(0) = (%.5f, %.5f, %.5f), J_hybrid %d x %d%n",
                where, ur5.name(), ur5.dof(), T_w_e[3], T_w_e[7], T_w_e[11], 6, ur5.dof());
    }
}
