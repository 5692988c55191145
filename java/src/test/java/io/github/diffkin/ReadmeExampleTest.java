package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.file.Path;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import org.junit.jupiter.api.Test;

/** The usage examples of java/README.md, run as written there. */
class ReadmeExampleTest {
    @Test
    void example() {
        Path modelFile = Fixtures.repo().resolve("models/puma560.json");
        // --- README example begins
        Robot puma = ModelLoader.load(modelFile); // immutable, share it freely
        Workspace ws = puma.newWorkspace(); // one per thread
        double[] q = {0.1, -0.4, 0.3, 0.0, 0.5, 0.2}; // radians
        double[] T_w_e = new double[16]; // row-major 4x4
        double[] J_hybrid = new double[6 * puma.dof()]; // row-major 6 x n

        puma.fk(q, ws, T_w_e);
        puma.jacobian(q, Frame.HYBRID, Order.WV, ws, J_hybrid);
        double vx_joint2 = J_hybrid[puma.dof() * Twist.LINEAR + 1]; // row v_x, column of joint 2
        // --- README example ends
        assertEquals(1.0, T_w_e[15]);
        double[] J_vw = puma.jacobian(q, Frame.HYBRID, Order.VW, ws, new double[36]);
        assertEquals(J_vw[puma.dof() * Order.VW.linear() + 1], vx_joint2, "v_x of joint 2 in either order");
    }

    @Test
    void urdfNamesAndExport() {
        Path urdfFile = Fixtures.repo().resolve("spec/vectors/urdf/panda.urdf");
        // --- README URDF example begins
        Robot ur5 = ModelLoader.load("ur5"); // a built-in model, by name
        Robot panda = ModelLoader.load(urdfFile, "panda_link0", "panda_link8"); // a URDF chain
        List<String> names = panda.variableNames(); // "panda_joint1", ...: the entries of q
        double[][] limits = panda.variableLimits(); // {lower, upper} of each entry, rad or m
        String model = ModelLoader.toJson(panda); // PoE space form, with names and limits
        String urdf = ModelLoader.toUrdf(ur5); // links base_link, link1, ..., tool0
        // --- README URDF example ends
        assertEquals("panda_joint1", names.get(0));
        assertEquals(-2.8973, limits[0][0]);
        assertEquals(
                panda.chainJointInfo(),
                ModelLoader.loadJson(model, "panda.json").chainJointInfo());
        assertTrue(urdf.contains("<link name=\"tool0\"/>"), urdf);
    }

    @Test
    void wholeBody() {
        Path urdfFile = Fixtures.repo().resolve("spec/vectors/urdf/panda.urdf");
        double[] q = {0.1, -0.7, 0.4, -2.0, 0.3, 1.6, -0.5};
        // --- README whole-body example begins
        Robot panda = ModelLoader.load(urdfFile, "panda_link0", "panda_link8");
        List<String> links = panda.linkNames(); // "panda_link0" (the base), ..., "panda_link7"
        List<FrameOnLink> frames = new ArrayList<>(panda.linkFrames()); // links 1..7
        frames.add(panda.point("panda_hand", new double[] {0, 0, 0.1})); // 10 cm along the hand's z
        int n = panda.dof();
        double[] J = new double[frames.size() * 6 * n]; // frame f's 6 x n Jacobian at J[6 n f ..]
        double[] T = new double[frames.size() * 16]; // frame f's pose at T[16 f ..]
        Workspace ws = panda.newWorkspace();

        panda.jacobians(q, Frame.HYBRID, Order.WV, frames, ws, J, T); // one walk of the chain
        double vz_point_joint2 = J[6 * n * 7 + n * (Twist.LINEAR + 2) + 1]; // the point's v_z, joint 2
        // --- README whole-body example ends
        assertEquals("panda_link7", links.get(7));
        double[] tool = new double[16];
        tool[0] = 1;
        tool[5] = 1;
        tool[10] = 1;
        tool[15] = 1;
        tool[11] = 0.1;
        Robot toHand = ModelLoader.load(urdfFile, "panda_link0", "panda_hand").withBaseTool(null, tool);
        double[] expected = toHand.jacobian(q, Frame.HYBRID, toHand.newWorkspace(), new double[6 * n]);
        assertEquals(expected[n * (Twist.LINEAR + 2) + 1], vz_point_joint2, 1e-12, "the chain to the hand, 10 cm on");
        for (int k = 1; k <= 7; k++) {
            for (int row = 0; row < 6; row++) {
                for (int c = k; c < n; c++) {
                    assertEquals(
                            0.0,
                            J[6 * n * (k - 1) + n * row + c],
                            "link " + k + " moves with joints 1.." + k + " only");
                }
            }
        }
        double[] poses = panda.frames(q, ws, new double[16 * 8]);
        Fixtures.assertClose(Arrays.copyOfRange(poses, 16, 128), Arrays.copyOfRange(T, 0, 112), 4, 1e-12, "link poses");
    }
}
