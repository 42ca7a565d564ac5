layout(location = 2) out vec3 normal;

void tutorial_main()
{
	normal = gl.NormalMatrix * Normal;
	gl_Position = ftransform_gl();
}
