layout(location = 1) out vec4 TexCoord0;

void tutorial_main()
{
	TexCoord0 = MultiTexCoord0;
	gl_Position = ftransform_gl();
}
