package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;

import java.util.List;
import org.junit.jupiter.api.Test;

/**
 * The lesson's planar 2R arm, l1 = 1, l2 = 0.8, q = (0.5, -0.3): the printed values to
 * 1e-4, and the closed forms computed here from l1, l2 and q.
 */
class LessonTest {
    private static final double L1 = 1.0, L2 = 0.8;
    private static final double[] Q = {0.5, -0.3};
    private static final int OMEGA_Z = Twist.ANGULAR + 2, V_X = Twist.LINEAR, V_Y = Twist.LINEAR + 1;

    private static final Robot DH = Robot.fromDh(
            List.of(DHJoint.revolute(L1, 0, 0, 0), DHJoint.revolute(L2, 0, 0, 0)), DHConvention.STANDARD, null, null);

    private static double entry(double[] J, int row, int col) {
        return J[2 * row + col];
    }

    @Test
    void hybridRowsMatchTheLessonAndTheClosedForm() {
        double[] J_hybrid = DH.jacobian(Q, Frame.HYBRID, Order.WV, DH.newWorkspace(), new double[12]);
        double[][] lesson = {{1, 1}, {-0.6384, -0.1589}, {1.6616, 0.7841}};
        double s1 = Math.sin(Q[0]), c1 = Math.cos(Q[0]);
        double s12 = Math.sin(Q[0] + Q[1]), c12 = Math.cos(Q[0] + Q[1]);
        double[][] closedForm = {{1, 1}, {-L1 * s1 - L2 * s12, -L2 * s12}, {L1 * c1 + L2 * c12, L2 * c12}};
        int[] rows = {OMEGA_Z, V_X, V_Y};
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 2; c++) {
                assertEquals(lesson[r][c], entry(J_hybrid, rows[r], c), 1e-4, "lesson row " + r + " col " + c);
                assertEquals(
                        closedForm[r][c], entry(J_hybrid, rows[r], c), 1e-12, "closed form row " + r + " col " + c);
            }
        }
    }

    @Test
    void spaceRowsMatchTheLesson() {
        double[] J_space = DH.jacobian(Q, Frame.SPACE, Order.WV, DH.newWorkspace(), new double[12]);
        double[][] lesson = {{1, 1}, {0, 0.4794}, {0, -0.8776}};
        double[][] closedForm = {{1, 1}, {0, L1 * Math.sin(Q[0])}, {0, -L1 * Math.cos(Q[0])}};
        int[] rows = {OMEGA_Z, V_X, V_Y};
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 2; c++) {
                assertEquals(lesson[r][c], entry(J_space, rows[r], c), 1e-4, "lesson row " + r + " col " + c);
                assertEquals(closedForm[r][c], entry(J_space, rows[r], c), 1e-12, "closed form row " + r + " col " + c);
            }
        }
    }

    @Test
    void bodyFormFirstColumnIsAdjointOfTheSecondExponential() {
        double[] B1 = {0, 0, 1, 0, L1 + L2, 0};
        double[] B2 = {0, 0, 1, 0, L2, 0};
        double[] M = SE3.identity(new double[16]);
        M[3] = L1 + L2;
        Robot body = Robot.fromPoe(new double[][] {B1, B2}, M, PoeForm.BODY, null, null);
        double[] J_body = body.jacobian(Q, Frame.BODY, Order.WV, body.newWorkspace(), new double[12]);
        double[] minusB2q2 = new double[6];
        for (int i = 0; i < 6; i++) {
            minusB2q2[i] = -B2[i] * Q[1];
        }
        double[] closedForm = SE3.adjointTimes(SE3.exp(minusB2q2, new double[16]), B1, new double[6]);
        double[] lesson = {0, 0, 1, -0.2955, 1.7553, 0};
        double[] dhBody = DH.jacobian(Q, Frame.BODY, Order.WV, DH.newWorkspace(), new double[12]);
        for (int r = 0; r < 6; r++) {
            assertEquals(lesson[r], entry(J_body, r, 0), 1e-4, "lesson row " + r);
            assertEquals(closedForm[r], entry(J_body, r, 0), 1e-12, "closed form row " + r);
            assertEquals(entry(dhBody, r, 0), entry(J_body, r, 0), 1e-12, "DH body row " + r);
            assertEquals(B2[r], entry(J_body, r, 1), 1e-12, "last body column is B2, row " + r);
        }
    }
}
