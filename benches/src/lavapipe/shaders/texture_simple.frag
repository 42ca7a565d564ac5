layout(location = 1) in vec4 TexCoord0;

void main()
{
	vec4 color = texture(tex,TexCoord0.st);
	FragColor = color;
}
