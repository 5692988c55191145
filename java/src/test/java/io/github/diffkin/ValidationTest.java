package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.junit.jupiter.params.ParameterizedTest;
import org.junit.jupiter.params.provider.CsvSource;

/** Every error code of spec/CONVENTIONS.md, section 9, and what its message names. */
class ValidationTest {
    private static final String JOINT =
            "{\"type\": \"revolute\", \"a\": 1.0, \"alpha\": 0.0, \"d\": 0.0, \"theta\": 0.0}";
    private static final String I4 = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";

    private static String dh(String joints) {
        return "{\"name\": \"t\", \"dh\": {\"convention\": \"standard\", \"joints\": [" + joints + "]}}";
    }

    private static String poe(String screws, String M) {
        return "{\"poe\": {\"form\": \"space\", \"screws\": [" + screws + "], \"M\": " + M + "}}";
    }

    private static DiffkinException load(String json) {
        return assertThrows(DiffkinException.class, () -> ModelLoader.loadJson(json, "model.json"));
    }

    private static void assertCode(String code, String json, String... mentions) {
        DiffkinException e = load(json);
        assertEquals(code, e.code(), e.getMessage());
        assertTrue(e.getMessage().startsWith("model.json: "), "names the source: " + e.getMessage());
        for (String m : mentions) {
            assertTrue(e.getMessage().contains(m), "mentions " + m + ": " + e.getMessage());
        }
    }

    @Test
    void validModelsLoad() {
        assertEquals(
                2, ModelLoader.loadJson(dh(JOINT + ", " + JOINT), "model.json").dof());
        assertEquals(
                1, ModelLoader.loadJson(poe("[0,0,1,0,0,0]", I4), "model.json").dof());
    }

    @Test
    void ioError(@TempDir Path dir) {
        Path missing = dir.resolve("missing.json");
        DiffkinException e = assertThrows(DiffkinException.class, () -> ModelLoader.load(missing));
        assertEquals("io_error", e.code());
        assertTrue(e.getMessage().contains(missing.toString()), e.getMessage());
    }

    @Test
    void loadNamesTheFile(@TempDir Path dir) throws Exception {
        Path file = dir.resolve("arm.json");
        Files.writeString(file, dh(JOINT.replace("\"a\"", "\"b\"")));
        DiffkinException e = assertThrows(DiffkinException.class, () -> ModelLoader.load(file));
        assertEquals("unknown_field", e.code());
        assertTrue(e.getMessage().startsWith(file + ": dh.joints[0]"), e.getMessage());
    }

    @ParameterizedTest(name = "json_syntax: {0}")
    @CsvSource(
            delimiter = '|',
            value = {
                "truncated            | '{\"dh\": {\"convention\": \"standard\"'",
                "trailing garbage     | '{\"name\": \"x\"} x'",
                "second value         | '{\"name\": \"x\"} {}'",
                "empty                | ''",
                "blank                | '   '",
                "NaN token            | '{\"dh\": {\"convention\": \"standard\", \"joints\": [{\"type\": \"revolute\", \"a\": NaN}]}}'",
                "Infinity token       | '{\"dh\": {\"convention\": \"standard\", \"joints\": [{\"type\": \"revolute\", \"a\": -Infinity}]}}'",
                "duplicate key        | '{\"name\": \"x\", \"name\": \"y\"}'",
                "comment              | '{\"name\": \"x\" /* c */}'",
            })
    void jsonSyntax(String what, String text) {
        DiffkinException e = load(text);
        assertEquals("json_syntax", e.code(), what + ": " + e.getMessage());
        assertTrue(e.getMessage().startsWith("model.json: "), e.getMessage());
    }

    @Test
    void jsonSyntaxGivesLineAndColumn() {
        assertCode("json_syntax", "{\n  \"name\": \"x\",\n  \"dh\": NaN\n}", "line 3", "column");
    }

    @Test
    void missingField() {
        assertCode("missing_field", "{\"dh\": {\"convention\": \"standard\"}}", "dh", "\"joints\"");
        assertCode("missing_field", dh(JOINT.replace(", \"alpha\": 0.0", "")), "dh.joints[0]", "\"alpha\"");
        assertCode("missing_field", "{\"poe\": {\"form\": \"space\", \"screws\": [[0,0,1,0,0,0]]}}", "poe", "\"M\"");
    }

    @Test
    void unknownField() {
        assertCode(
                "unknown_field",
                dh(JOINT + ", " + JOINT.replace("\"alpha\"", "\"alpah\"")),
                "dh.joints[1]",
                "\"alpah\"");
        assertCode("unknown_field", "{\"nmae\": \"x\", " + dh(JOINT).substring(1), "\"nmae\"");
    }

    @Test
    void wrongType() {
        assertCode("wrong_type", dh(JOINT.replace("\"a\": 1.0", "\"a\": \"1.0\"")), "dh.joints[0].a", "number");
        assertCode("wrong_type", "{\"dh\": {\"convention\": \"standard\", \"joints\": {}}}", "dh.joints", "array");
        assertCode("wrong_type", "[]", "object");
        assertCode("wrong_type", dh(JOINT).replace("\"name\": \"t\"", "\"name\": 3"), "name", "string");
        assertCode("wrong_type", dh(JOINT.replace("\"revolute\"", "null")), "dh.joints[0].type");
        assertCode("wrong_type", poe("[0,0,1,0,0,true]", I4), "poe.screws[0][5]");
    }

    @Test
    void wrongShape() {
        assertCode("wrong_shape", poe("[0,0,1,0,0]", I4), "poe.screws[0]", "6", "5");
        assertCode("wrong_shape", poe("[0,0,1,0,0,0]", "[[1,0,0,0],[0,1,0,0],[0,0,1,0]]"), "poe.M", "4x4", "3 rows");
        assertCode(
                "wrong_shape",
                dh(JOINT).replace("}}", "}, \"base\": [[1,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}"),
                "base[0]",
                "4",
                "3");
    }

    @Test
    void nonFinite() {
        assertCode(
                "non_finite",
                dh(JOINT + ", " + JOINT.replace("\"d\": 0.0", "\"d\": 1e400")),
                "dh.joints[1].d",
                "got 1e400,");
        assertCode("non_finite", poe("[0,0,1,0,0,-1e999]", I4), "poe.screws[0][5]");
        StringBuilder huge = new StringBuilder("1");
        huge.append("0".repeat(400));
        assertCode("non_finite", dh(JOINT.replace("\"a\": 1.0", "\"a\": " + huge)), "dh.joints[0].a");
    }

    @Test
    void modelForm() {
        assertCode("model_form", "{\"name\": \"x\"}", "\"urdf\"", "got none");
        assertCode(
                "model_form",
                "{\"dh\": {\"convention\": \"standard\", \"joints\": [" + JOINT + "]}, "
                        + poe("[0,0,1,0,0,0]", I4).substring(1),
                "got 2 of them");
        assertCode(
                "model_form",
                "{\"urdf\": {\"path\": \"x.urdf\"}, " + poe("[0,0,1,0,0,0]", I4).substring(1),
                "got 2 of them");
    }

    @Test
    void emptyChain() {
        assertCode("empty_chain", dh(""), "dh.joints");
        assertCode("empty_chain", poe("", I4), "poe.screws");
        assertEquals(
                "empty_chain",
                assertThrows(DiffkinException.class, () -> Robot.fromDh(List.of(), DHConvention.STANDARD, null, null))
                        .code());
        assertEquals(
                "empty_chain",
                assertThrows(
                                DiffkinException.class,
                                () -> Robot.fromPoe(
                                        new double[0][], SE3.identity(new double[16]), PoeForm.SPACE, null, null))
                        .code());
    }

    @Test
    void unknownNames() {
        assertCode(
                "unknown_convention",
                dh(JOINT).replace("standard", "craig"),
                "dh.convention",
                "\"craig\"",
                "\"modified\"");
        assertCode("unknown_joint_type", dh(JOINT.replace("revolute", "helical")), "dh.joints[0].type", "\"helical\"");
        assertCode("unknown_joint_type", dh(JOINT.replace("revolute", "screw")), "dh.joints[0].type");
        assertCode("unknown_form", poe("[0,0,1,0,0,0]", I4).replace("space", "hybrid"), "poe.form", "\"hybrid\"");
        assertCode(
                "unknown_angle_unit", "{\"angle_unit\": \"grad\", " + dh(JOINT).substring(1), "angle_unit", "\"grad\"");
        assertEquals(
                "unknown_frame",
                assertThrows(DiffkinException.class, () -> Frame.of("world")).code());
        assertEquals(
                "unknown_order",
                assertThrows(DiffkinException.class, () -> Order.of("xyz")).code());
        assertEquals(
                "unknown_convention",
                assertThrows(DiffkinException.class, () -> DHConvention.of("craig"))
                        .code());
        assertEquals(
                "unknown_form",
                assertThrows(DiffkinException.class, () -> PoeForm.of("world")).code());
        assertEquals(Frame.HYBRID, Frame.of("hybrid"));
        assertEquals(Order.VW, Order.of("vw"));
    }

    @Test
    void badScrewAxis() {
        assertCode("bad_screw_axis", poe("[0,0,1,0,0,0], [0,0,2,0,0,0]", I4), "poe.screws[1]", "|omega| = 2");
        assertCode("bad_screw_axis", poe("[0,0,1.000000002,0,0,0]", I4), "poe.screws[0]");
        ModelLoader.loadJson(poe("[0,0,1.0000000005,0,0,0]", I4), "within 1e-9");
        assertEquals(
                "bad_screw_axis",
                assertThrows(
                                DiffkinException.class,
                                () -> Robot.fromPoe(
                                        new double[][] {{0, 0.5, 0, 0, 0, 0}},
                                        SE3.identity(new double[16]),
                                        PoeForm.BODY,
                                        null,
                                        null))
                        .code());
    }

    @Test
    void badPrismaticAxis() {
        assertCode("bad_prismatic_axis", poe("[0,0,0,0,0,2]", I4), "poe.screws[0]", "|v| = 2");
        assertCode("bad_prismatic_axis", poe("[0,0,0,0,0,0]", I4), "poe.screws[0]");
    }

    @Test
    void notRigid() {
        assertCode("not_rigid", poe("[0,0,1,0,0,0]", "[[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"), "poe.M");
        assertCode("not_rigid", poe("[0,0,1,0,0,0]", "[[-1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"), "poe.M", "det");
        assertCode(
                "not_rigid",
                dh(JOINT).replace("}}", "}, \"tool\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1e-6,1]]}"),
                "tool");
        assertCode("not_rigid", poe("[0,0,1,0,0,0]", "[[1,0,0,0],[0,1,2e-9,0],[0,0,1,0],[0,0,0,1]]"), "poe.M");
        ModelLoader.loadJson(poe("[0,0,1,0,0,0]", "[[1,0,0,0],[0,1,5e-10,0],[0,0,1,0],[0,0,0,1]]"), "within 1e-9");
        double[] scaled = SE3.identity(new double[16]);
        scaled[10] = 1.1;
        assertEquals(
                "not_rigid",
                assertThrows(
                                DiffkinException.class,
                                () -> Robot.fromDh(
                                        List.of(DHJoint.revolute(1, 0, 0, 0)), DHConvention.STANDARD, scaled, null))
                        .code());
    }

    @Test
    void qShapeAndNonFiniteQ() {
        Robot robot = ModelLoader.loadJson(dh(JOINT + ", " + JOINT), "model.json");
        Workspace ws = robot.newWorkspace();
        DiffkinException e = assertThrows(DiffkinException.class, () -> robot.fk(new double[3], ws, new double[16]));
        assertEquals("q_shape", e.code());
        assertTrue(e.getMessage().contains("expected 2") && e.getMessage().contains("got 3"), e.getMessage());
        assertEquals(
                "q_shape",
                assertThrows(
                                DiffkinException.class,
                                () -> robot.jacobian(null, Frame.SPACE, Order.WV, ws, new double[12]))
                        .code());
        e = assertThrows(
                DiffkinException.class,
                () -> robot.jacobian(new double[] {0, Double.NaN}, Frame.BODY, Order.WV, ws, new double[12]));
        assertEquals("non_finite", e.code());
        assertTrue(e.getMessage().contains("q[1]"), e.getMessage());
        assertEquals(
                "non_finite",
                assertThrows(
                                DiffkinException.class,
                                () -> robot.frames(new double[] {Double.POSITIVE_INFINITY, 0}, ws, new double[48]))
                        .code());
    }

    @Test
    void nullFrameOrOrder() {
        Robot robot = ModelLoader.loadJson(dh(JOINT), "model.json");
        assertEquals(
                "unknown_frame",
                assertThrows(
                                DiffkinException.class,
                                () -> robot.jacobian(
                                        new double[1], null, Order.WV, robot.newWorkspace(), new double[6]))
                        .code());
        assertEquals(
                "unknown_order",
                assertThrows(
                                DiffkinException.class,
                                () -> robot.jacobian(
                                        new double[1], Frame.SPACE, null, robot.newWorkspace(), new double[6]))
                        .code());
    }

    @Test
    void buffersAndWorkspacesOfTheWrongSize() {
        Robot robot = ModelLoader.loadJson(dh(JOINT + ", " + JOINT), "model.json");
        assertWrongShape(() -> robot.fk(new double[2], robot.newWorkspace(), new double[9]), "fk out", "double[9]");
        assertWrongShape(
                () -> robot.jacobian(new double[2], Frame.SPACE, robot.newWorkspace(), new double[6]),
                "jacobian out",
                "double[12]");
        assertWrongShape(() -> robot.frames(new double[2], robot.newWorkspace(), null), "frames out", "null");
        assertWrongShape(() -> robot.fk(new double[2], new Workspace(1), new double[16]), "workspace", "2");
        assertWrongShape(() -> robot.fk(new double[2], null, new double[16]), "workspace");
        assertWrongShape(() -> new Workspace(0), "capacity");
        assertWrongShape(() -> SE3.inverse(new double[9], new double[16]), "double[16]");
        double[] A = SE3.identity(new double[16]);
        assertThrows(IllegalArgumentException.class, () -> SE3.multiply(A, A, A));
        robot.fk(new double[2], new Workspace(5), new double[16]);
    }

    private static void assertWrongShape(org.junit.jupiter.api.function.Executable call, String... mentions) {
        DiffkinException e = assertThrows(DiffkinException.class, call);
        assertEquals("wrong_shape", e.code(), e.getMessage());
        for (String m : mentions) {
            assertTrue(e.getMessage().contains(m), "mentions " + m + ": " + e.getMessage());
        }
    }

    @Test
    void degreesConvertFileAnglesOnly() {
        String deg = "{\"angle_unit\": \"deg\", \"dh\": {\"convention\": \"modified\", \"joints\": ["
                + "{\"type\": \"revolute\", \"a\": 0.5, \"alpha\": 90, \"d\": 0.1, \"theta\": 30},"
                + "{\"type\": \"prismatic\", \"a\": 0.2, \"alpha\": -45, \"d\": 0.3, \"theta\": 0}]}}";
        Robot fromFile = ModelLoader.loadJson(deg, "deg.json");
        Robot inRadians = Robot.fromDh(
                List.of(
                        DHJoint.revolute(0.5, Math.PI / 2, 0.1, Math.PI / 6),
                        DHJoint.prismatic(0.2, -Math.PI / 4, 0.3, 0)),
                DHConvention.MODIFIED,
                null,
                null);
        KinematicsProperties.assertSameKinematics(inRadians, fromFile, new double[] {0.4, 0.25}, 1e-12);
    }
}
